// error: 2:20: no form of `sqrt` takes (float, float)
surface t() { Ci = sqrt(1, 2); }
