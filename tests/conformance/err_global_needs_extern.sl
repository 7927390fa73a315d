// error: 2:37: global `P` is not visible in a function without `extern`
float f(float x) { return x * xcomp(P); }
surface t() { Ci = f(1); }
