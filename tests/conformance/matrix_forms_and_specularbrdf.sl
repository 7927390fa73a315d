// translate, rotate and scale of a matrix (applied before m, as
// RiTranslate and friends concatenate), and specularbrdf.
// expect: Ci = 3 4 5
// expect: turned = -1 0 0
// expect: brdf = 1 1 1
surface t(output varying color turned = 0, brdf = 0) {
    matrix m = scale(translate(matrix 1, vector(1, 2, 3)), point(2, 2, 2));
    point p = transform(m, point(1, 1, 1));
    Ci = color(p);
    matrix r = rotate(matrix 1, PI / 2, vector(0, 0, 1));
    vector v = vtransform(r, vector(0, 1, 0));
    turned = color(round(xcomp(v)), round(ycomp(v)), round(zcomp(v)));
    brdf = specularbrdf(vector(0, 0, 1), normal(0, 0, 1), vector(0, 0, 1), 0.1);
}
