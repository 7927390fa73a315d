/* clouds.sl - patchy fog, an atmosphere shader: the density of fractal
   noise in world space is integrated along the eye ray (midpoint rule,
   `steps` samples), so near objects stay clear and far ones sink into
   drifting cloud. */
#include "noises.h"

volume clouds(float density = 0.25, frequency = 0.35, steps = 12;
              uniform float octaves = 4;
              color cloudcolor = color(0.78, 0.82, 0.9))
{
    point Pw = transform("world", P);
    point Ew = transform("world", E);
    vector stepv = (Pw - Ew) / steps;
    float ds = length(stepv);
    float transmit = 1, i;
    for (i = 0.5; i < steps; i += 1) {
        point x = (Ew + stepv * i) * frequency;
        float d = density * max(0, fBm(x, octaves, 2, 0.5) + 0.35);
        transmit *= exp(-d * ds);
    }
    Ci = Ci * transmit + cloudcolor * (1 - transmit);
    Oi = Oi * transmit + (1 - transmit);
}
