// error: 3:20: unknown identifier `undefined_thing`
#define BAD (undefined_thing * 2)
surface t() { Ci = BAD; }
