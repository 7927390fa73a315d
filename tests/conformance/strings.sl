// expect: Ci = 1 1 0
surface t(string name = "wood") { string full = concat(name, ".tx"); Ci = color(match("wo+d", name), full == "wood.tx" ? 1 : 0, 0); }
