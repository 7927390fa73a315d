// error: 2:20: unknown function `frobnicate`
surface t() { Ci = frobnicate(1); }
