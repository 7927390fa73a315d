// expect: Ci = 1 0 0
surface t() { float r = random(); Ci = color(r >= 0 && r < 1 ? 1 : 0, 0, 0); }
