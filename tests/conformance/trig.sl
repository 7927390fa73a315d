// expect: Ci = 1 1 180
surface t() { Ci = color(sin(PI / 2), cos(0), degrees(PI)); }
