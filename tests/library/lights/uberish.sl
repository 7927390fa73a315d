/* uberish - one light, several kinds, picked by a string parameter, in
 * the manner of uberlight; the cone is measured in "eye" space's old name.
 */
light uberish(string lighttype = "spot"; float intensity = 1;
              color lightcolor = 1; float coneangle = 0.5, conedelta = 0.1;
              point from = point "eye" (0, 0, 0);
              point to = point "eye" (0, 0, 1))
{
    vector axis = normalize(to - from);
    if (lighttype == "omni") {
        illuminate(from) {
            Cl = intensity * lightcolor / (L . L);
        }
    } else if (lighttype == "distant") {
        solar(axis, 0) {
            Cl = intensity * lightcolor;
        }
    } else {
        illuminate(from, axis, coneangle) {
            float cosangle = (L . axis) / length(L);
            float atten = smoothstep(cos(coneangle), cos(coneangle - conedelta), cosangle);
            Cl = atten * intensity * lightcolor;
        }
    }
}
