/* stripes.h - a helper and a macro from a header. */
#define FREQ 4
float stripe(float x)
{
    float f = mod(x * FREQ, 1);
    return step(0.5, f);
}
