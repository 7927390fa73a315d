// error: 3:20: unknown function `noize`
float bump_height(float x) { return x; }
surface t() { Ci = noize(P) + bump_heigth(s); }
