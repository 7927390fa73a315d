// expect: Ci = 4 0 0
surface t()
{
    Ci = color(4, 0, 0);
}
