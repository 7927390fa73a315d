/* stripes.h: pattern helpers in the style of the book's headers. */
#ifndef STRIPES_H
#define STRIPES_H 1

float pulse(float edge0, edge1, fuzz, x)
{
    return smoothstep(edge0 - fuzz, edge0, x) - smoothstep(edge1, edge1 + fuzz, x);
}

float stripes(float x; float width)
{
    return pulse(0.5 - width / 2, 0.5 + width / 2, 0.02, mod(x, 1));
}

#endif
