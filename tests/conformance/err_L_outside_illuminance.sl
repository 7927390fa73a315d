// error: 2:26: `L` is only defined inside an `illuminance` loop
surface t() { Ci = color(L); }
