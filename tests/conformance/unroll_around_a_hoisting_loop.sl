// A loop of a constant trip count unrolled around a loop that hoists its
// invariants: each unrolled iteration computes the hoisted values again
// (the second iteration once used the first's, out of their scope:
// invalid IR at -O2; found by the grammar fuzzer).
// expect: Ci = 6 6 6
surface unroll_hoist()
{
    float i, k;
    Ci = 0;
    for (i = 0; i < 2; i += 1) {
        if (u >= 0) {
            k = 0;
            while (k < t * 0 + 3) {
                Ci += 1;
                k += 1;
            }
        }
    }
}
