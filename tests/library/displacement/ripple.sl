/* ripple.sl: concentric ripples, displacing along the normal. */
displacement
ripple(float Km = 0.03; float frequency = 20)
{
    float r = distance(point (0.5, 0.5, 0), point (s, t, 0));
    P += Km * sin(r * frequency * 2 * PI) * normalize(N);
    N = calculatenormal(P);
}
