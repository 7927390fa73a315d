// expect: Ci = 1 2 3
#pragma nolint
surface t() {
    Ci = color(1, 2, 3);
}
