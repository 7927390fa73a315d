/* dented.sl - a displacement with turbulent dents, in the manner of the
 * RenderMan Companion. */
displacement dented(float Km = 0.1; float frequency = 2;)
{
    float size = 1.0, magnitude = 0, i;
    point P2 = transform("shader", P) * frequency;
    for (i = 0; i < 6.0; i += 1) {
        /* Sum of octaves of |snoise|. */
        magnitude += abs(.5 - noise(P2 * size)) / size;
        size *= 2.0;
    }
    P = P - normalize(N) * (magnitude * magnitude * magnitude) * Km;
    N = calculatenormal(P);
}
