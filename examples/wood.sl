/* wood.sl - "Using noise": concentric rings perturbed by noise, in the
 * manner of the RenderMan Companion's wood. */
surface wood(float Ka = 1, Kd = .6, Ks = .3, roughness = .15;
             float ringscale = 12, grainscale = 40, txtscale = 1;
             color lightwood = color(0.57, 0.29, 0.13),
                   darkwood = color(0.26, 0.12, 0.05))
{
    point PP, PQ;
    float r, grain;
    normal Nf;
    vector V;

    PP = txtscale * transform("shader", P);
    PP += noise(PP);                      /* perturb the rings */
    PQ = PP;
    r = sqrt(xcomp(PP) * xcomp(PP) + ycomp(PP) * ycomp(PP)) * ringscale;
    r += abs(noise(r));
    r = mod(r, 1);
    r = smoothstep(0, .8, r) - smoothstep(.83, 1, r);
    grain = float noise(PQ * grainscale);
    color Ct = mix(lightwood, darkwood, r * (0.7 + 0.3 * grain));

    Nf = faceforward(normalize(N), I);
    V = -normalize(I);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * specular(Nf, V, roughness));
}
