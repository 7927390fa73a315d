/* shadowspot.sl - the standard RenderMan spotlight with a shadow: with
 * shadowname "raytrace" (or a map's name, which Salt does not read yet)
 * a ray is cast from each point toward the light; "" casts none. */
light shadowspot(float intensity = 1;
                 color lightcolor = 1;
                 point from = point "shader" (0, 0, 0);
                 point to = point "shader" (0, 0, 1);
                 float coneangle = radians(30);
                 float conedeltaangle = radians(5);
                 float beamdistribution = 2;
                 string shadowname = "";
                 float samples = 16;
                 float blur = 0;
                 float bias = 0.01)
{
    uniform vector A = (to - from) / length(to - from);
    uniform float cosoutside = cos(coneangle),
                  cosinside = cos(coneangle - conedeltaangle);
    illuminate(from, A, coneangle) {
        float cosangle = (L . A) / length(L);
        float atten = pow(cosangle, beamdistribution) / (L . L);
        atten *= smoothstep(cosoutside, cosinside, cosangle);
        if (shadowname != "")
            atten *= 1 - shadow(shadowname, Ps, "samples", samples,
                                "blur", blur, "bias", bias);
        Cl = atten * intensity * lightcolor;
    }
}
