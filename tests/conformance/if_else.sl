// expect: Ci = 1 0 2
surface t() { float a = 0, b = 0, c = 0; if (1 < 2) a = 1; else a = 5; if (1 > 2) b = 3; if (0) c = 1; else if (1) c = 2; else c = 3; Ci = color(a, b, c); }
