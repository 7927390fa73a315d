// expect: Ci = 3 2 0
surface t() { float i, j, hits = 0; for (i = 0; i < 5; i += 1) { for (j = 0; j < 5; j += 1) { if (i == 3 && j == 2) break 2; } } Ci = color(i, j, 0); }
