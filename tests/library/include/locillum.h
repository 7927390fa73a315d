/* locillum.h - local illumination models, written as the classic
 * collections write them: functions that run their own illuminance loop
 * and name the loop's L and Cl with extern.
 */
#ifndef LOCILLUM_H
#define LOCILLUM_H 1

/* Rough diffuse: a simplified Oren-Nayar term. */
color LocIllumRough(normal N; vector V; float sigma)
{
    extern point P;
    float s2 = sigma * sigma;
    float A = 1 - 0.5 * s2 / (s2 + 0.33);
    float B = 0.45 * s2 / (s2 + 0.09);
    float ndotv = N . V;
    color C = 0;
    illuminance(P, N, PI / 2) {
        extern vector L;
        extern color Cl;
        vector Ln = normalize(L);
        float ndotl = N . Ln;
        float gamma = normalize(V - N * ndotv) . normalize(Ln - N * ndotl);
        float a = max(acos(ndotl), acos(ndotv));
        float b = min(acos(ndotl), acos(ndotv));
        C += Cl * ndotl * (A + B * max(0, gamma) * sin(a) * tan(b));
    }
    return C;
}

/* A toon ramp: light counts in steps. */
color LocIllumBands(normal N; float bands)
{
    extern point P;
    color C = 0;
    illuminance(P, N, PI / 2) {
        extern vector L;
        extern color Cl;
        float d = max(0, normalize(L) . N);
        C += Cl * floor(d * bands + 0.5) / bands;
    }
    return C;
}

#endif
