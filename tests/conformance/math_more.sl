// expect: Ci = 3 -1 0.25
surface t() { Ci = color(floor(3.7), ceil(-1.5), mod(-1.75, 1)); }
