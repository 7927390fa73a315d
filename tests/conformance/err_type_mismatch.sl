// error: 2:33: type mismatch: expected color, found point
surface t() { point p = 0; Ci = p; }
