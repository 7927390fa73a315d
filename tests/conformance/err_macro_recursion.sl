// error: 4:20: macro `A` expands to itself
#define A B
#define B A
surface t() { Ci = A; }
