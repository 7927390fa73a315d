// expect: Ci = 8 2 0
surface t() { matrix m = 2; matrix n = m * m; Ci = color(determinant(m) / 2, comp(n, 0, 0) / 2, comp(n, 0, 1)); }
