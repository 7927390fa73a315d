// expect: Ci = 1 1 1
surface t() { float a = noise(s); float b = noise(s, t); float c = noise(P); float d = noise(P, 2); color e = noise(P); point f = pnoise(P, point(4, 4, 4)); Ci = 1; }
