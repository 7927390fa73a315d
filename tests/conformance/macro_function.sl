// expect: Ci = 7 12 0
#define ADD(a, b) ((a) + (b))
#define MUL(a, b) ((a) * (b))
surface t() { Ci = color(ADD(3, 4), MUL(ADD(1, 2), 4), 0); }
