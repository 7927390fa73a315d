// expect: Ci = 42 0 0
float sqrt(float x) { return 42; }
surface t() { Ci = color(sqrt(4), 0, 0); }
