// expect: Ci = 1 1 1
surface t() { float n = noise(P * 10); float sn = snoise(P * 10); Ci = color(n >= 0 && n <= 1 ? 1 : 0, sn >= -1.1 && sn <= 1.1 ? 1 : 0, 1); }
