/* screen.sl - a wire screen in the style of BMRT's screen_aa: filtered
 * pulse trains in s and t cut holes in the surface. */
#include "patterns.h"

#define FREQ 10

surface screen(float Ka = 1, Kd = .75, Ks = .4, roughness = .1;
               color specularcolor = 1;
               float density = 0.25, frequency = FREQ)
{
    varying float ss = mod(s * frequency, 1);
    varying float tt = mod(t * frequency, 1);
    uniform float d = density;
    float fws = filterwidth(s * frequency), fwt = filterwidth(t * frequency);
    float wire = 1 - (1 - filteredpulsetrain(d, s * frequency, fws)) * (1 - filteredpulsetrain(d, t * frequency, fwt));
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = wire;
    Ci = Oi * (Cs * (Ka * ambient() + Kd * diffuse(Nf)) + specularcolor * Ks * specular(Nf, V, roughness));
}
