// expect: Ci = 7 -1 0.75
surface t() { Ci = color(1 + 2 * 3, 2 - 3, 3 / 4.0); }
