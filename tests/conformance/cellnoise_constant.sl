// expect: Ci = 1 0 0
surface t() { Ci = color(cellnoise(point(1.2, 3.4, 5.6)) == cellnoise(point(1.9, 3.1, 5.01)) ? 1 : 0, 0, 0); }
