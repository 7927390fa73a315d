// Six loops of constant trip counts, nested: unrolling once multiplied
// them out (about 280 s of CPU at -O2); now each attempt is bounded.
surface nest()
{
    float x = 0, i0, i1, i2, i3, i4, i5;
    for (i0 = 0; i0 < 16; i0 += 1)
        for (i1 = 0; i1 < 16; i1 += 1)
            for (i2 = 0; i2 < 16; i2 += 1)
                for (i3 = 0; i3 < 16; i3 += 1)
                    for (i4 = 0; i4 < 16; i4 += 1)
                        for (i5 = 0; i5 < 16; i5 += 1)
                            x += 1;
    Ci = x;
}
