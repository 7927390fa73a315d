/* checker.sl - a box-filtered checkerboard in s and t, lit like plastic. */
#include "patterns.h"

#define CHECKS 8

surface checker(float Kd = .8, Ka = .2, frequency = CHECKS;
                color blackcolor = color(0.05, 0.05, 0.1);
                color whitecolor = color "hsv" (0.12, 0.5, 1))
{
    float ss = s * frequency;
    float tt = t * frequency;
    float fw = max(filterwidth(ss), filterwidth(tt));
    /* A square wave in each direction; their product is the checker. */
    float a = filteredpulsetrain(0.5, ss, fw);
    float b = filteredpulsetrain(0.5, tt, fw);
    float check = a * b + (1 - a) * (1 - b);
    color base = mix(blackcolor, whitecolor, check);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * base * (Ka * ambient() + Kd * diffuse(Nf));
}
