/* gobo.sl - a spotlight seen through a procedural cookie: fractal noise
   on the plane in front of the light breaks its beam into dappled
   patches, as leaves would (a light shader). `__nonspecular` tells
   `specular()` to leave this light out. */
#include "noises.h"

light gobo(float intensity = 1;
           color lightcolor = 1;
           point from = point "shader" (0, 0, 0);
           point to = point "shader" (0, 0, 1);
           float coneangle = radians(30), conedeltaangle = radians(5);
           float frequency = 5, threshold = 0.05;
           uniform float octaves = 3;
           float __nonspecular = 0)
{
    uniform vector A = (to - from) / length(to - from);
    uniform vector up = abs(ycomp(A)) < 0.9 ? vector(0, 1, 0) : vector(1, 0, 0);
    uniform vector X = normalize(up ^ A);
    uniform vector Y = A ^ X;
    uniform float cosoutside = cos(coneangle),
                  cosinside = cos(coneangle - conedeltaangle);
    illuminate(from, A, coneangle) {
        float cosangle = (L . A) / length(L);
        /* Where the ray to Ps crosses the plane one unit along the axis. */
        float depth = L . A;
        point g = point((L . X) / depth, (L . Y) / depth, 0) * frequency;
        float leaves = smoothstep(threshold - 0.1, threshold + 0.1,
                                  fBm(g, octaves, 2, 0.5));
        Cl = intensity * lightcolor * leaves
             * smoothstep(cosoutside, cosinside, cosangle) / (L . L);
    }
}
