// expect: Ci = 9 4 0
float sq(float x) { return x * x; }
surface t() { Ci = color(sq(3), sq(-2), 0); }
