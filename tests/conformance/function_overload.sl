// expect: Ci = 1 3 0
float f(float x) { return 1; }
float f(point x) { return 3; }
surface t() { Ci = color(f(0.5), f(point(1, 2, 3)), 0); }
