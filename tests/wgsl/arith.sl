surface arith(float Kd = 0.5) { Ci = color(s * Kd, t + 1, mod(s, 0.25)); }
