/* filterwidth.h - Salt stdlib: filter-width estimates for antialiasing.
 *
 * The macros many RenderMan shaders expect from a header of this name:
 * the width of a value's change across one shading sample, never below
 * MINFILTWIDTH so that divisions by it stay finite.
 */
#ifndef SALT_FILTERWIDTH_H
#define SALT_FILTERWIDTH_H 1

#define MINFILTWIDTH 1.0e-6
#define filterwidth(x)  max(abs(Du(x) * du) + abs(Dv(x) * dv), MINFILTWIDTH)
#define filterwidthp(p) max(sqrt(area(p)), MINFILTWIDTH)
#define fadeout(g, g_avg, featuresize, fwidth) \
        mix(g, g_avg, smoothstep(.2, .6, (fwidth) / (featuresize)))

#endif
