// error: 2:24: syntax error: unexpected `;`
surface t() { Ci = 1 + ; }
