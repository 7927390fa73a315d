// expect: Ci = 1 0 0
#include "patterns.h"
surface t() { Ci = color(pulse(0, 1, 0.5), pulse(0, 1, 2), 0); }
