// Strings built as the shader runs: `concat` and `format` of a string
// chosen at run time make a string that compares equal to a literal of
// the same text (interned with the kernel's strings), on the interpreter
// and the CPU backend; the GPU backend refuses such a kernel.
// gpu-refuses: building a string as the shader runs
// expect: Ci = 1 1 0
// expect: n = 3
surface t(output varying float n = 0) {
    string a = "one";
    if (xcomp(P) > 100)
        a = "two";
    string b = concat(a, "-", "x");
    Ci = color(b == "one-x" ? 1 : 0,
               format("%s:%d", a, 3) == "one:3" ? 1 : 0,
               concat(a, a) == "twotwo" ? 1 : 0);
    string grown = "";
    float i;
    for (i = 0; i < 3; i += 1) {
        grown = concat(grown, "x");
        if (grown == "xx")
            n = 2;
    }
    n += grown == "xxx" ? 1 : 0;
}
