// error: 2:1: #error stop here
#error stop here
surface t() { Ci = 1; }
