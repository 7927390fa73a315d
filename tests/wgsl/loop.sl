surface loop() { float i, sum = 0; for (i = 0; i < 4; i += 1) { if (i == 2) continue; sum += i; } Ci = sum; }
