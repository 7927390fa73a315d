// expect: Ci = 0.1 0.1 0.1
surface t() { Ci = ambient(); }
