// expect: Ci = 1 1 1
surface t() { Ci = color(s >= 0 && s <= 1 ? 1 : 0, length(N) > 0.99 ? 1 : 0, Os == color(1, 1, 1) ? 1 : 0); }
