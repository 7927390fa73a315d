// expect: Ci = 5 0 0
float outer(float x) {
    float base = 2;
    float inner(float y) { extern float base; return base + y; }
    return inner(x);
}
surface t() { Ci = color(outer(3), 0, 0); }
