// expect: Ci = 0.5 3 1
surface t() { Ci = color(smoothstep(0, 1, 0.5), mix(2, 4, 0.5), max(min(1, 5), 0)); }
