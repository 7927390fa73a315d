// expect: Ci = 5 0 0
surface t(string texname = "") { color c = 5; if (texname != "") c = texture(texname); Ci = color(xcomp(c), 0, 0); }
