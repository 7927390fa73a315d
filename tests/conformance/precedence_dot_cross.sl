// expect: Ci = 3 0 1
surface t() { vector a = (1, 0, 0), b = (0, 1, 0); float d = a . (a + b) * 3; vector c = a ^ b; Ci = color(d, 0, zcomp(c)); }
