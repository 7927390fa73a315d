// error: 2:29: unknown identifier `foo`
surface t() { Ci = color(1, foo, 0); }
