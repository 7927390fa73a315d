// `extern vector L; extern color Cl;` name the light loop's variables:
// inside a function's own `illuminance` (the book's locillum.h) and in a
// function called from the caller's loop. Both equal diffuse().
// expect: Ci = 0.7155418 0.7155418 0.7155418
color LocIllumDiffuse(normal N) {
    color C = 0;
    extern point P;
    illuminance(P, N, PI / 2) {
        extern vector L; extern color Cl;
        C += Cl * (normalize(L) . N);
    }
    return C;
}
color brdf(normal Nn) {
    extern vector L; extern color Cl;
    return Cl * max(0, normalize(L) . Nn);
}
surface t() {
    normal Nf = normalize(N);
    color viaCaller = 0;
    illuminance(P, Nf, PI / 2) { viaCaller += brdf(Nf); }
    color own = LocIllumDiffuse(Nf);
    Ci = color(comp(own, 0), comp(viaCaller, 0), comp(diffuse(Nf), 0));
}
