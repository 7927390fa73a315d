// expect: Ci = 0.5 0 0
surface t() { Ci = color(noise("perlin02", point(1, 2, 3)), 0, 0); }
