// expect: Ci = 10 4 0
surface t() { float i, sum = 0; for (i = 0; i < 5; i += 1) sum += i; Ci = color(sum, i - 1, 0); }
