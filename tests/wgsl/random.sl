surface random_color() { Ci = color random(); }
