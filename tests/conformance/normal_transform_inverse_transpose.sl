// expect: Ci = 0.5 1 0
// Normals transform by the inverse transpose: a stretch in x shrinks n.x.
surface t() {
    matrix m = matrix(2, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  5, 6, 7, 1);
    normal n = ntransform(m, normal(1, 1, 0));
    Ci = color(xcomp(n), ycomp(n), zcomp(n));
}
