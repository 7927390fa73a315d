/* wrong_call.sl: a built-in called with the wrong arguments and an
   unknown function (fails on purpose). */
surface
wrong_call()
{
    float a = smoothstep(0, 1);
    Ci = frobnicate(P);
}
