// error: 2:1: unterminated conditional directive
#ifdef X
surface t() { Ci = 1; }
