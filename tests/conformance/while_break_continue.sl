// expect: Ci = 8 6 0
surface t() { float i = 0, odd = 0; while (1) { i += 1; if (i > 7) break; if (mod(i, 2) == 0) continue; odd += 1; } Ci = color(i, odd + 2, 0); }
