// expect: Ci = 1.5 0 0
surface t() { Ci = color(spline("linear", 0.5, 0, 1, 2, 3), 0, 0); }
