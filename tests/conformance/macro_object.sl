// expect: Ci = 3 0 0
#define THREE 3
surface t() { Ci = color(THREE, 0, 0); }
