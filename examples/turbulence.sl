/* turbulence.sl - "Using noise": a sum of |snoise| octaves. */
#include "noises.h"

surface turbulence(float Ka = .3, Kd = .7, frequency = 2;
                   uniform float octaves = 6, lacunarity = 2, gain = .5;
                   color base = color(0.9, 0.5, 0.2))
{
    point PP = transform("shader", P) * frequency;
    float turb = turbulence(PP, octaves, lacunarity, gain);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * base * clamp(turb, 0, 1) * (Ka * ambient() + Kd * diffuse(Nf));
}
