// expect: Ci = 1 1 0
surface t() { float f = float noise(P); color c = color noise(P); float same = (c == color(f, f, f)) ? 0 : 1; Ci = color(f >= 0 && f <= 1 ? 1 : 0, same, 0); }
