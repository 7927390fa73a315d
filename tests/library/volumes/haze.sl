/* haze.sl: exponential haze towards a colour, as atmosphere shaders do. */
volume
haze(float density = 0.2; color hazecolor = color (0.7, 0.75, 0.8))
{
    float d = 1 - exp(-length(I) * density);
    Ci = mix(Ci, hazecolor, d);
    Oi = mix(Oi, color (1, 1, 1), d);
}
