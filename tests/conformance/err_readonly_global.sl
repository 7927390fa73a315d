// error: 2:15: cannot assign to `P`: it is read-only in surface shaders
surface t() { P = 0; Ci = 0; }
