// expect: Ci = 0.5 0.5 0.5
surface t() { color c = 0.5; Ci = c; }
