// error: 2:22: a shader cannot return a value
surface t() { return 1; }
