// expect: Ci = 1 -1 0
float sgn(float x) { if (x > 0) return 1; if (x < 0) return -1; return 0; }
surface t() { Ci = color(sgn(5), sgn(-3), sgn(0)); }
