// expect: Ci = 2 0.5 1
surface t() { Ci = color(sqrt(4), clamp(0.5, 0, 1), step(0.5, 0.7)); }
