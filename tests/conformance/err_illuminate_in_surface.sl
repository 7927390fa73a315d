// error: 2:15: `illuminate` is only allowed in light shaders
surface t() { illuminate(P) { Ci = 1; } }
