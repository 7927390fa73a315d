// error: 2:15: unterminated comment
surface t() { /* never closed
Ci = 1; }
