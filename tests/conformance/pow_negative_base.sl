// pow is C's: a negative base with an integral exponent is a number
// (pow(cosang, 1/roughness) in classic light shaders); with a fractional
// one, Salt gives 0 where C gives NaN, on every backend.
// expect: Ci = -8 0.25 0
// expect: f = -0.125
surface t(output varying float f = 0) {
    Ci = color(pow(-2, 3), pow(-2, -2), pow(-2, 0.5));
    f = pow(-2, -3);
}
