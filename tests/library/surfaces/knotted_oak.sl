/* knotted_oak - rings bumped in the surface itself: the surface moves P
 * and recomputes N before shading, as older shaders did.
 */
surface knotted_oak(float Ka = 1, Kd = 0.7, Km = 0.02, ringfreq = 8;
                    color light = color(0.75, 0.55, 0.3);
                    color dark = color(0.4, 0.22, 0.1))
{
    point PP = transform("shader", P);
    float r = sqrt(xcomp(PP) * xcomp(PP) + zcomp(PP) * zcomp(PP)) * ringfreq
            + 0.3 * noise(PP * 3);
    float ring = smoothstep(0.2, 0.8, mod(r, 1));
    P += Km * ring * normalize(N);
    N = calculatenormal(P);
    normal Nf = faceforward(normalize(N), I);
    color wood = mix(light, dark, ring);
    Oi = Os;
    Ci = Os * wood * (Ka * ambient() + Kd * diffuse(Nf));
}
