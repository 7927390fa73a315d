// expect: Ci = 2 1 0
surface t() { float a = 1 > 0 ? 2 : 3; float b = (a == 2 && !(a < 0)) ? 1 : 0; float c = (a < 0 || a > 5) ? 1 : 0; Ci = color(a, b, c); }
