// error: 2:26: unknown color space "cmyk"
surface t() { Ci = color "cmyk" (1, 0, 0); }
