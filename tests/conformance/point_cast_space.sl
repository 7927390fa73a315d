// expect: Ci = 0 0 2.5
surface t() { point p = point "object" (0, 0, 0); Ci = color(p); }
