// A surface may move P and recompute N (RISpec: both are read-write in a
// surface; the book's oak.sl bumps in the surface), and the shading sees
// the new values. The default plane lies at z = 2 and s runs along x at
// half a unit of s per unit of x, so moving P by 0.5 s along N (z) at
// the centre (s = 0.5) gives z = 2.25 and a slope of 0.25: the normal
// tilts by atan(0.25) against x, -sin(atan(0.25)) = -0.2425356.
// expect: Ci = -0.2425356 0 2.25
surface t(float Km = 0.5) {
    normal Nn = normalize(N);
    P += Km * s * Nn;
    N = calculatenormal(P);
    normal Nb = normalize(N);
    Ci = color(xcomp(Nb), ycomp(Nb), zcomp(P));
}
