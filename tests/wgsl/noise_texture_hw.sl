surface noise_texture_hw() { Ci = noise("olano:eval=texture-hw", point(s, t, 0) * 4); }
