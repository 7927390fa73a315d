surface noise_olano() { Ci = snoise("olano", s * 8, t * 8); }
