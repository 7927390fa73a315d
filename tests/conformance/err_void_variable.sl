// error: 2:15: variables cannot be `void`
surface t() { void x; Ci = 1; }
