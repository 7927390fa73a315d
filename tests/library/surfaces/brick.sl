/* brick.sl: bricks with mortar, after the classic course-notes shader. */
#include "stripes.h"

surface
brick(float Ka = 1, Kd = 0.8;
      color brickcolor = color (0.5, 0.15, 0.14);
      color mortarcolor = color (0.5, 0.5, 0.5);
      float brickwidth = 0.25, brickheight = 0.08, mortarthickness = 0.01)
{
    float bmwidth = brickwidth + mortarthickness;
    float bmheight = brickheight + mortarthickness;
    float scoord = s / bmwidth, tcoord = t / bmheight;
    float row = floor(tcoord);
    if (mod(row * 0.5, 1) == 0)
        scoord += 0.5;
    float w = step(mortarthickness / bmwidth, mod(scoord, 1));
    float h = step(mortarthickness / bmheight, mod(tcoord, 1));
    color Ct = mix(mortarcolor, brickcolor, w * h);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Ct * (Ka * ambient() + Kd * diffuse(Nf));
}
