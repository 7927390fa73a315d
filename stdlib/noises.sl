/* noises.sl - Salt stdlib: fractal sums of noise (also as noises.h).
 *
 * fBm and turbulence, and filtered variants that stop adding octaves once
 * an octave's frequency passes the Nyquist limit of the filter width (the
 * idiom of Larry Gritz's header of the same name). The noise method is
 * whatever `noise`/`snoise` select (`--noise METHOD`).
 */
#ifndef SALT_NOISES_H
#define SALT_NOISES_H 1

#include "filterwidth.h"

/* Signed noise filtered to its average (0) as the filter widens. */
#define filteredsnoise(p, width) (snoise(p) * (1 - smoothstep(0.2, 0.75, width)))

/* Fractional Brownian motion: sum of `octaves` octaves of signed noise. */
float fBm(point p; uniform float octaves, lacunarity, gain)
{
    varying float sum = 0;
    varying point pp = p;
    uniform float amp = 1;
    uniform float i;
    for (i = 0; i < octaves; i += 1) {
        sum += amp * snoise(pp);
        amp *= gain;
        pp *= lacunarity;
    }
    return sum;
}

/* fBm that drops the octaves whose frequency exceeds the filter's limit. */
float filteredfBm(point p; float filtwidth; uniform float maxoctaves, lacunarity, gain)
{
    varying float sum = 0;
    varying point pp = p;
    varying float fw = filtwidth;
    uniform float amp = 1;
    uniform float i;
    for (i = 0; i < maxoctaves && fw < 1; i += 1) {
        sum += amp * filteredsnoise(pp, fw);
        amp *= gain;
        pp *= lacunarity;
        fw *= lacunarity;
    }
    return sum;
}

/* Turbulence: sum of absolute values of signed noise. */
float turbulence(point p; uniform float octaves, lacunarity, gain)
{
    varying float sum = 0;
    varying point pp = p;
    uniform float amp = 1;
    uniform float i;
    for (i = 0; i < octaves; i += 1) {
        sum += amp * abs(snoise(pp));
        amp *= gain;
        pp *= lacunarity;
    }
    return sum;
}

#endif
