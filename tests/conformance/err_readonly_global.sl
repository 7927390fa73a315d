// error: 2:15: cannot assign to `Ng`: it is read-only in surface shaders
surface t() { Ng = 0; Ci = 0; }
