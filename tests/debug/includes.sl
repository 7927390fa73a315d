/* Includes and macros: values computed in stripes.h. */
#include "stripes.h"
#define SCALE(v) ((v) * 0.75)

surface includes()
{
    float a = stripe(s);
    float b = SCALE(a + t);
    Ci = color(a, b, 0);
    Oi = 1;
}
