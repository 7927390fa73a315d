/* noise3d.sl - "Using noise": plain 3D noise in shader space. */
surface noise3d(float Ka = .3, Kd = .7, frequency = 4;
                color lo = color(0.05, 0.1, 0.3), hi = color(1, 0.9, 0.6))
{
    point PP = transform("shader", P) * frequency;
    float n = noise(PP);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * mix(lo, hi, n) * (Ka * ambient() + Kd * diffuse(Nf));
}
