// error: 2:35: unknown identifier `nothere`
float neverused(float x) { return nothere * x; }
surface t() { Ci = 1; }
