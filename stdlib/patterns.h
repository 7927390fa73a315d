/* patterns.h - Salt stdlib: pulses and steps, plain and box-filtered. */
#ifndef SALT_PATTERNS_H
#define SALT_PATTERNS_H 1

#include "filterwidth.h"

/* 1 for edge0 <= x < edge1, 0 elsewhere. */
#define pulse(a, b, x) (step((a), (x)) - step((b), (x)))

/* 1 inside [a, b) of each period, repeated every `period`. */
#define repeatpulse(a, b, period, x) pulse((a), (b), mod((x), (period)))

/* Integral of step(e, x) from -inf to x, for box filtering. */
#define intstep(e, x) max((x) - (e), 0)

/* A step filtered by a box of width w centred on x. */
float filteredstep(float edge, x, w)
{
    return clamp((x + w / 2 - edge) / w, 0, 1);
}

/* A pulse filtered by a box of width fw centred on x. */
float filteredpulse(float edge0, edge1, x, fw)
{
    float x0 = x - fw / 2;
    float x1 = x0 + fw;
    return max(0, (min(x1, edge1) - max(x0, edge0)) / fw);
}

/* Integral of a pulse train of duty `d` (period 1), for box filtering. */
float pulsetrainint(float d, x)
{
    return d * floor(x) + min(d, x - floor(x));
}

/* A periodic pulse (period 1, on for the first `d`) filtered by width fw. */
float filteredpulsetrain(float d, x, fw)
{
    float x0 = x - fw / 2;
    float x1 = x0 + fw;
    return (pulsetrainint(d, x1) - pulsetrainint(d, x0)) / fw;
}

#endif
