// expect: Cl = 2 2 2
light t(float intensity = 2; point from = point "shader" (0, 0, 0)) { illuminate(from) { Cl = intensity; } }
