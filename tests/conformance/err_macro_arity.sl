// error: 3:20: macro `F` takes 2 arguments, 1 given
#define F(a, b) (a + b)
surface t() { Ci = F(1); }
