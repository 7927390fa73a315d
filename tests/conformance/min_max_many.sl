// RISpec's min and max take two or more values (per component for
// triples); the ray-type queries are 0 for the camera rays Salt shades.
// expect: Ci = 1 5 7
// expect: lo = 1 2 0
surface t(output varying color lo = 0) {
    float a = min(3, 1, 2);
    float b = max(2, 5, 4, 1);
    Ci = color(a, b, max(7, 3) + isindirectray() + isphotonray());
    lo = min(color(1, 4, 3), color(2, 2, 2), color(5, 6, 0));
}
