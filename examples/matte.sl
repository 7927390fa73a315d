/* matte.sl - a diffuse surface. */
surface matte(float Ka = 1, Kd = 1; color tint = color "rgb" (0.9, 0.6, 0.3))
{
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * tint * Cs * (Ka * ambient() + Kd * diffuse(Nf));
}
