// error: 3:25: unknown identifier `aaa`
// error: 3:40: unknown identifier `bbb`
surface t() { float x = aaa; float y = bbb; Ci = 1; }
