// expect: Ci = 5 3 0
surface t() { float i, j, n = 0; for (i = 0; i < 5; i += 1) { for (j = 0; j < 5; j += 1) { if (j == 1) continue 2; n += 1; } } Ci = color(i, 3, 0); }
