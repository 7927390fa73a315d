// Two large local colour arrays: at 65,536 elements each they took 3.2 GB
// of interpreter registers at 64x64 in the playground once (a request's
// working memory is bounded now); kept smaller here, for the fuzzer.
surface arrays()
{
    color a[8192];
    color b[8192];
    a[3] = 1;
    b[4] = a[3];
    Ci = b[4];
}
