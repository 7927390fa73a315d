// Every colour space of RISpec, to and from RGB: ctransform's forms and
// colour casts. rgb (0.2, 0.6, 0.4): green is largest, so the hue is
// (2 + (b - r) / (max - min)) / 6.
// expect: Ci = 0.4166667 0.6666667 0.6
// expect: hsl = 0.4166667 0.5 0.4
// expect: from_hsv = 0.2 0.6 0.4
// expect: from_hsl = 0.2 0.6 0.4
// expect: from_xyY = 0.2 0.6 0.4
// expect: from_yiq = 0.2 0.6 0.4
// expect: xyz_alias = 0 0 0
surface t(output varying color hsl = 0, from_hsv = 0, from_hsl = 0,
          from_xyY = 0, from_yiq = 0, xyz_alias = 0) {
    color c = color(0.2, 0.6, 0.4);
    Ci = ctransform("hsv", c);
    hsl = ctransform("rgb", "hsl", c);
    from_hsv = ctransform("hsv", "rgb", Ci);
    color l = hsl;
    from_hsl = color "hsl" (comp(l, 0), comp(l, 1), comp(l, 2));
    color xyY = ctransform("xyY", c);
    from_xyY = color "xyY" (comp(xyY, 0), comp(xyY, 1), comp(xyY, 2));
    from_yiq = ctransform("YIQ", "rgb", ctransform("YIQ", c));
    xyz_alias = ctransform("xyz", c) - ctransform("XYZ", c);
}
