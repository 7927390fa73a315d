// expect: Ci = 1 0 0
surface t() { Ci = color(luminance(color(1, 1, 1)), 0, 0); }
