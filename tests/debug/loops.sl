/* Loops: for with break and continue, while, and an fBm sum. */
surface loops(float octaves = 5)
{
    float sum = 0, amp = 1, i;
    for (i = 0; i < octaves; i += 1) {
        if (i == 1)
            continue;
        sum += amp * s;
        amp *= 0.5;
        if (sum > 1.2)
            break;
    }
    float n = 0;
    while (n * n < 10)
        n += 1;
    Ci = color(sum, n / 4, amp);
    Oi = 1;
}
