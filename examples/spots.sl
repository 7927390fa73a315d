/* spots.sl - polka dots from cellnoise: one jittered dot per lattice
   cell of shader space, each in its own random color. */
#include "filterwidth.h"

surface spots(float Ka = 1, Kd = .7, frequency = 5, radius = 0.3;
              color background = color(0.9, 0.85, 0.75))
{
    point Pp = transform("shader", P) * frequency;
    point cell = point(floor(xcomp(Pp)), floor(ycomp(Pp)), floor(zcomp(Pp)));
    vector jitter = (vector cellnoise(cell) - 0.5) * (1 - 2 * radius);
    point centre = cell + vector(0.5, 0.5, 0.5) + jitter;
    float d = distance(Pp, centre);
    float fw = filterwidthp(Pp);
    float inside = 1 - smoothstep(radius - fw, radius + fw, d);
    color dotcolor = color cellnoise(cell + vector(17, 5, 3));
    color base = mix(background, dotcolor, inside);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * base * (Ka * ambient() + Kd * diffuse(Nf));
}
