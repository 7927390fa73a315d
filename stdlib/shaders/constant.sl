/* constant.sl - the surface color, unlit. */
surface constant()
{
    Oi = Os;
    Ci = Os * Cs;
}
