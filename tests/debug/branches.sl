/* Control flow: if/else chains and the ternary operator. */
surface branches(float threshold = 0.5)
{
    float x = s;
    float band;
    if (x < threshold * 0.5)
        band = 0;
    else if (x < threshold)
        band = 1;
    else
        band = 2;
    float y = band > 1 ? x * 2 : x / 2;
    Ci = color(band / 2, y, t);
    Oi = 1;
}
