// expect: Ci = 5 1 0
surface t() { vector v = (3, 4, 0); Ci = color(length(v), length(normalize(v)), 0); }
