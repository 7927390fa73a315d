// error: 2:2: unknown preprocessor directive `#frob`
#frob
surface t() { Ci = 1; }
