// expect: Ci = 0 1 0
surface t() { Ci = color "hsv" (1.0 / 3, 1, 1); }
