// A function may read and write shader globals without `extern`, as
// PRMan 3.x accepted, with a warning (RSL wants the declaration).
// warning: 6:36: global `s` used in a function without `extern`
// warning: 7:23: global `Ci` used in a function without `extern`
// expect: Ci = 0.5 0.5 0.25
float half_s(float x) { return x * s; }
void paint(float a) { Ci = color(a, a, a * 0.5); }
surface t() { paint(half_s(1)); }
