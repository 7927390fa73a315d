/* displace.h - move P along a direction measured in a named space, the
 * way the book's displacement helpers do: the space is a string argument.
 */
float Displace(vector dir; string space; float amp; float truedisp)
{
    extern point P;
    extern normal N;
    float spacescale = length(vtransform(space, dir));
    vector Ndisp = dir * (amp / max(spacescale, 1e-6));
    P += truedisp * Ndisp;
    N = calculatenormal(P + (1 - truedisp) * Ndisp);
    return spacescale * amp;
}
