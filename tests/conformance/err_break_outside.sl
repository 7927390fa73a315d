// error: 2:15: `break` outside a loop
surface t() { break; Ci = 1; }
