/* background.sl - the standard imager: a colour behind everything the
   objects leave uncovered, and an opaque result. */
imager background(color background = 1)
{
    Ci += (1 - alpha) * background;
    Oi = 1;
    alpha = 1;
}
