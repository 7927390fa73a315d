// expect: Ci = 6 2 9
surface t() { float a = 1; a += 5; float b = 4; b -= 2; float c = 3; c *= 6; c /= 2; Ci = color(a, b, c); }
