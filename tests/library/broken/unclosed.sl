/* unclosed.sl: a missing parenthesis (fails on purpose). */
surface
unclosed()
{
    Ci = color (1, 0, 0;
}
