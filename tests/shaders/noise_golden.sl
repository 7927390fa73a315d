/* noise_golden.sl - the layout of OSL's noise tests: four columns for
 * 1D, 2D, 3D and 4D noise over a rotated, scaled (s, t) domain; the top
 * half float noise, the bottom half color noise. Render on the plane
 * scene (t grows downwards); the method comes from --noise. */
surface noise_golden(float scale = 6, angle = 0.5)
{
    float col = floor(s * 4);
    float fs = s * 4 - col;
    float ft = mod(t * 2, 1);
    float u = (fs * cos(angle) - ft * sin(angle)) * scale;
    float v = (fs * sin(angle) + ft * cos(angle)) * scale;
    point p = point(u, v, u * 0.5 - v * 0.25);
    float w = u * 0.3 + v * 0.7;
    if (t < 0.5) {
        float n;
        if (col == 0) n = noise(u);
        else if (col == 1) n = noise(u, v);
        else if (col == 2) n = noise(p);
        else n = noise(p, w);
        Ci = n;
    } else {
        color c;
        if (col == 0) c = color noise(u);
        else if (col == 1) c = color noise(u, v);
        else if (col == 2) c = color noise(p);
        else c = color noise(p, w);
        Ci = c;
    }
    Oi = 1;
}
