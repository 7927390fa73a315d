// expect: Ci = 0 0 2.5
surface t() { point p = transform("world", "current", point(0, 0, 0)); Ci = color(p); }
