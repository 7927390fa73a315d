// A string argument known at the call is known in the function's body
// (functions are inlined): a space named by a parameter of a helper, as
// the book's displace.h passes it, and `==` on the argument.
// expect: Ci = 1 2 2
// expect: scale = 3
float pick(string which; float x) {
    if (which == "one")
        return x;
    return 2 * x;
}
float lengthin(vector dir; string space) {
    return length(vtransform(space, dir));
}
surface t(string mode = "two"; string dispspace = "world";
          output varying float scale = 0) {
    Ci = color(pick("one", 1), pick("other", 1), pick(mode, 1));
    scale = lengthin(vector(0, 3, 0), dispspace);
}
