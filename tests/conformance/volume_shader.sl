// expect: Ci = 0.25 0.25 0.25
volume t(float density = 1) { Ci = mix(Ci, color(0.5, 0.5, 0.5), 0.5); }
