/* flicker.sl: a point light whose intensity wavers with noise. */
light
flicker(float intensity = 1; color lightcolor = 1;
        point from = point "shader" (0, 0, 0); float rate = 3)
{
    float w = 0.75 + 0.25 * noise(time * rate);
    illuminate(from) {
        Cl = intensity * w * lightcolor / (L . L);
    }
}
