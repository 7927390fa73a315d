// error: 2:31: recursive call of `f`
float f(float x) { return x + f(x); }
surface t() { Ci = f(1); }
