// expect: Ci = 5 1 0
surface t() { point a = (0, 0, 0), b = (3, 4, 0); vector r = reflect(vector(0, -1, 0), vector(0, 1, 0)); Ci = color(distance(a, b), ycomp(r), 0); }
