// expect: Ci = -0.125 -0.6666667 -0.75
// Matrix division is multiplication by the inverse (cofactors on the GPU).
surface t() {
    matrix m = matrix(2, 0, 0, 0,  0, 3, 0, 0,  1, 0, 4, 0,  1, 2, 3, 1);
    matrix i = 1 / m;
    Ci = color(comp(i, 2, 0), comp(i, 3, 1), comp(i, 3, 2));
}
