/* bumpy.sl - bumps from a texture's brightness (when one is named). */
displacement bumpy(float Km = 1; string texturename = "")
{
    if (texturename != "") {
        float amp = Km * float texture(texturename, s, t);
        P += amp * normalize(N);
        N = calculatenormal(P);
    }
}
