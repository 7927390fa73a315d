/* clay - rough diffuse with a banded rim, from locillum.h. */
#include "locillum.h"

surface clay(float Ka = 1, Kd = 0.8, roughness = 0.4, bands = 0;
             color rimcolor = color(1, 0.9, 0.7))
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    color diffusepart = LocIllumRough(Nf, V, roughness);
    if (bands > 0)
        diffusepart = LocIllumBands(Nf, bands);
    Oi = Os;
    Ci = Os * Cs * (Ka * ambient() + Kd * diffusepart)
       + rimcolor * pow(1 - max(0, Nf . V), 4.0f);
}
