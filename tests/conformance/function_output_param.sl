// expect: Ci = 2 3 0
void split(float x; output float a, b) { a = x - 1; b = x; }
surface t() { float p, q; split(3, p, q); Ci = color(p, q, 0); }
