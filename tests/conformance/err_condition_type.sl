// error: 2:19: a condition must be a comparison, not a point
surface t() { if (P) Ci = 1; }
