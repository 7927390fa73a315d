// Strings chosen at run time: a string assigned under a condition that
// varies keeps whichever value ran (here the assignment never runs), is
// compared by id, chosen by ?:, names a coordinate system (a choice among
// the kernel's spaces), and changes between a loop's iterations.
// expect: Ci = 0 1 1
// expect: n = 2
// expect: moved = 0 0 0
surface t(output varying float n = 0; output varying color moved = 1) {
    string a = "one";
    if (xcomp(P) > 100)
        a = "two";
    string b = (zcomp(P) > 0) ? "world" : "current";
    Ci = color(a == "two" ? 1 : 0, a == "one" ? 1 : 0, b != "current" ? 1 : 0);
    string c = "x";
    float i;
    for (i = 0; i < 3; i += 1) {
        if (c == "y")
            n += 1;
        c = "y";
    }
    moved = color(transform(b, P) - transform("world", P));
}
