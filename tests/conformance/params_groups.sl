// expect: Ci = 1 0.5 2
surface t(float Ka = 1, Kd = .5; uniform float Ks = 2;) { Ci = color(Ka, Kd, Ks); }
