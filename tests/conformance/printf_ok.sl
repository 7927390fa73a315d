// expect: Ci = 1 0 0
surface t() { printf("P = %p, s = %.3f\n", P, s); Ci = color(1, 0, 0); }
