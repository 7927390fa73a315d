// error: 4:10: unknown identifier `roughnes`
surface t(float roughness = 0.1) {
    float spread = 2;
    Ci = roughnes * spread;
}
