/* typo.sl: a misspelt variable (fails on purpose). */
surface
typo(float Kd = 0.5)
{
    Ci = Cs * Kdd;
}
