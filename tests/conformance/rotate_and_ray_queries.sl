// rotate() about an axis through two points (x turns towards y about
// z), raylevel() and isshadowray() of a camera ray, occlusion() where
// the run has no ray scene (no geometry: nothing hides the point), and
// indirectdiffuse() where nothing casts its rays (black).
// expect: Ci = 1 2 0
// expect: rays = 0 0 0
surface t(output varying color rays = 1) {
    point q = rotate(point(2, 1, 0), PI / 2, point(1, 1, 0), point(1, 1, 5));
    Ci = color(xcomp(q), ycomp(q), zcomp(q));
    rays = color(raylevel(), isshadowray(), occlusion(P, N, 16))
         + indirectdiffuse(P, N, 16);
}
