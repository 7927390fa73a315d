/* vignette.sl - an imager: a background colour behind the objects, then
   a darkening towards the corners of the frame (P is the pixel's raster
   position; NDC space spans the frame from 0 to 1). */
imager vignette(color background = color(0.42, 0.5, 0.62);
                float strength = 0.6, inner = 0.35)
{
    point ndc = transform("NDC", P);
    float dx = xcomp(ndc) - 0.5, dy = ycomp(ndc) - 0.5;
    float r = sqrt(dx * dx + dy * dy) / sqrt(0.5);
    float dark = 1 - strength * smoothstep(inner, 1, r);
    Ci = (Ci + (1 - alpha) * background) * dark;
    Oi = 1;
    alpha = 1;
}
