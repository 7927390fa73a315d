/* tint.sl: an imager that warms the picture. */
imager
tint(color warm = color (1, 0.9, 0.8))
{
    Ci *= warm;
}
