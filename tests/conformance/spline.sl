// expect: Ci = 1 2 0
surface t() { Ci = color(spline(0, 0, 1, 2, 3), spline(1, 0, 1, 2, 3), 0); }
