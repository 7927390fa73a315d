// expect: result = 4
surface t(output float result = 0) { result = 2 * 2; Ci = 0; }
