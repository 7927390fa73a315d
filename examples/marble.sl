/* marble.sl - "Using noise": veins from a colour spline driven by
 * turbulence. */
#include "noises.h"

surface marble(float Ka = .4, Kd = .6, Ks = .4, roughness = .1, veinfreq = 1.5;
               uniform float octaves = 6)
{
    point PP = transform("shader", P) * veinfreq;
    float turb = turbulence(PP, octaves, 2, 0.5);
    float x = clamp(0.5 + 0.5 * sin(xcomp(PP) * 3 + turb * 4), 0, 1);
    color Ct = spline(x,
                      color(0.90, 0.88, 0.85), color(0.90, 0.88, 0.85),
                      color(0.75, 0.72, 0.70), color(0.45, 0.40, 0.42),
                      color(0.20, 0.18, 0.22), color(0.80, 0.78, 0.75),
                      color(0.90, 0.88, 0.85), color(0.90, 0.88, 0.85));
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * specular(Nf, V, roughness));
}
