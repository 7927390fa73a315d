// expect: Ci = 6 3 30
surface t() { float a[3] = {1, 2, 3}; float s = 0, i; for (i = 0; i < 3; i += 1) s += a[i]; a[1] = 10; Ci = color(s, arraylength(a), a[1] * a[2]); }
