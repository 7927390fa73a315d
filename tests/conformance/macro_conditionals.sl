// expect: Ci = 1 2 3
#define A 1
#if A == 1 && defined(A)
#define X 1
#else
#define X 9
#endif
#ifdef B
#define Y 9
#elif defined A
#define Y 2
#endif
#ifndef C
#define Z 3
#endif
#undef A
#ifdef A
#error A should be undefined
#endif
surface t() { Ci = color(X, Y, Z); }
