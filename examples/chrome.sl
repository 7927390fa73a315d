/* chrome.sl - a mirror: the colour trace() sees along the reflected ray
 * (the RIB scene's own objects, shaded by their shaders), tinted, with a
 * highlight from the lights. */
surface chrome(float Kr = .85, Ks = .6, roughness = .05;
               color tint = color(0.9, 0.93, 1))
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (tint * Kr * trace(P, reflect(normalize(I), Nf))
               + Ks * specular(Nf, V, roughness));
}
