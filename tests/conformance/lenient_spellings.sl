// Spellings the classic collections use and PRMan accepted: a storage
// class on a function's type, locals named like shader types, `;;` in a
// parameter list (a macro ending in `;`), C's `0.5f`, `[i]` on a colour.
// expect: Ci = 0.25 0.5 0.75
// expect: k = 0.5
#define EXTRA output varying float k = 0;
uniform float half() { return 0.5f; }
surface t(float Kd = 1; EXTRA;) {
    color light = color(0.25, 0.5, 0.25);
    float volume = 3.0F;
    light[2] = light[1] + light[0];
    k = half();
    Ci = light * Kd + 0 * volume;
}
