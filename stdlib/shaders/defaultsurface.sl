/* defaultsurface.sl - what a renderer shows with no Surface: lit from
   the eye, so every object is visible without lights. */
surface defaultsurface(float Kd = .8, Ka = .2)
{
    float facing = abs(normalize(I) . normalize(N));
    Oi = Os;
    Ci = Os * Cs * (Ka + Kd * facing);
}
