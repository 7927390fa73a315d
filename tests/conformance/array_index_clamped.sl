// expect: Ci = 1 3 0
surface t() { float a[3] = {1, 2, 3}; Ci = color(a[-5], a[99], 0); }
