// expect: P = 0 0 2.6
displacement t(float Km = 0.1) { P += Km * normalize(N) * -1; N = calculatenormal(P); }
