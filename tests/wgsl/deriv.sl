surface deriv() {
    float f = s * s * t;
    Ci = color(Du(f), Dv(f), 0);
    Oi = 1;
}
