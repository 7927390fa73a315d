// expect: Ci = 0 1 0
surface t() { Ci = color(filterstep(0.5, 0.1), filterstep(0.5, 0.9), 0); }
