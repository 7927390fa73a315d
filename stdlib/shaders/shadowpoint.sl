/* shadowpoint.sl - pointlight with a shadow (see shadowspot.sl). */
light shadowpoint(float intensity = 1; color lightcolor = 1;
                  point from = point "shader" (0, 0, 0);
                  string shadowname = "raytrace";
                  float samples = 1;
                  float blur = 0;
                  float bias = 0.01)
{
    illuminate(from) {
        Cl = intensity * lightcolor / (L . L);
        if (shadowname != "")
            Cl *= 1 - shadow(shadowname, Ps, "samples", samples,
                             "blur", blur, "bias", bias);
    }
}
