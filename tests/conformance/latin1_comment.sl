// A Latin-1 byte in a comment (café): the file is read as Latin-1.
// expect: Ci = 1 0 0
surface t() { Ci = color(1, 0, 0); }
