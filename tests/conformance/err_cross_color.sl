// error: 2:20: operator `^` cannot combine color and color
surface t() { Ci = Cs ^ Cs; }
