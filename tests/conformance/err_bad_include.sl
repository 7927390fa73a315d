// error: 2:10: cannot find include file `nosuch.h`
#include "nosuch.h"
surface t() { Ci = 1; }
