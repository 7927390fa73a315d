// error: 2:26: unknown noise method "nosuch"
surface t() { Ci = noise("nosuch", P); }
