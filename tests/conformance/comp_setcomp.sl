// expect: Ci = 7 2 9
surface t() { point p = (1, 2, 3); setxcomp(p, 7); setcomp(p, 2, 9); Ci = color(xcomp(p), comp(p, 1), zcomp(p)); }
