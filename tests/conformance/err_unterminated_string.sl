// error: 2:22: unterminated string literal
surface t() { printf("oops); Ci = 1; }
