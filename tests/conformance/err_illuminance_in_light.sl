// error: 2:13: `illuminance` is only allowed in surface and volume shaders
light t() { illuminance(P) { Cl = 1; } }
