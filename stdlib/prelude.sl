/* prelude.sl - Salt stdlib: the lighting functions of RSL, written in RSL
 * as the RenderMan Interface Specification defines them. Every shader sees
 * them; a shader's own function of the same name and types shadows them.
 */

color diffuse(normal Nn)
{
    extern point P;
    color C = 0;
    illuminance(P, Nn, PI / 2)
        C += Cl * (normalize(L) . Nn);
    return C;
}

/* Lights with a parameter `__nonspecular` of 1 add no highlight (the
   convention of RenderMan's standard lights). */
color specular(normal Nn; vector V; float roughness)
{
    extern point P;
    color C = 0;
    illuminance(P, Nn, PI / 2) {
        float nonspecular = 0;
        lightsource("__nonspecular", nonspecular);
        vector H = normalize(normalize(L) + V);
        C += Cl * pow(max(0, Nn . H), 1 / roughness) * (1 - nonspecular);
    }
    return C;
}

color phong(normal Nn; vector V; float size)
{
    extern point P;
    color C = 0;
    vector R = reflect(-normalize(V), normalize(Nn));
    illuminance(P, Nn, PI / 2) {
        vector Ln = normalize(L);
        C += Cl * pow(max(0, R . Ln), size);
    }
    return C;
}
