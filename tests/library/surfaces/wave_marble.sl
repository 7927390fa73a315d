/* wave_marble.sl: turbulence as BMRT's examples sum it. */
surface
wave_marble(float Kd = 0.7, Ks = 0.3, roughness = 0.15;
            float octaves[3] = { 1, 2, 4 })
{
    point PP = transform("shader", P);
    float sum = 0, i;
    for (i = 0; i < 3; i += 1)
        sum += abs(snoise(PP * octaves[i])) / octaves[i];
    float v = 0.5 + 0.5 * sin(xcomp(PP) * 4 + sum * 6);
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Ci = Os * (color (v, v, 0.9) * Kd * diffuse(Nf) + Ks * specular(Nf, V, roughness));
    Oi = Os;
}
