/* banded.sl: stripes from the library's header, with noise. */
#include "stripes.h"

surface
banded(uniform float Kd = 0.9; varying float freq = 6;
       uniform float width = 0.4; output varying float band = 0)
{
    band = stripes(t * freq + 0.2 * snoise(P * 3), width);
    normal Nf = faceforward(normalize(N), I);
    Ci = mix(color (0.1, 0.2, 0.5), color (0.9, 0.8, 0.3), band) * Kd * diffuse(Nf);
    Oi = Os;
}
