// expect: Ci = 0.25 0.5 0.75
surface t() { Ci = color "rgb" (0.25, 0.5, 0.75); }
