// expect: Ci = 1 0 0
surface t() { color c = 0; float count = 0; illuminance(P) { count += 1; } Ci = color(count, 0, 0); }
