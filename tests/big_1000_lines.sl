/* generated 1000-line shader */
float f0(float x; float y) {
    float a = x * 1 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f1(float x; float y) {
    float a = x * 2 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f2(float x; float y) {
    float a = x * 3 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f3(float x; float y) {
    float a = x * 4 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f4(float x; float y) {
    float a = x * 5 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f5(float x; float y) {
    float a = x * 6 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f6(float x; float y) {
    float a = x * 7 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f7(float x; float y) {
    float a = x * 8 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f8(float x; float y) {
    float a = x * 9 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f9(float x; float y) {
    float a = x * 10 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f10(float x; float y) {
    float a = x * 11 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f11(float x; float y) {
    float a = x * 12 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f12(float x; float y) {
    float a = x * 13 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f13(float x; float y) {
    float a = x * 14 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f14(float x; float y) {
    float a = x * 15 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f15(float x; float y) {
    float a = x * 16 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f16(float x; float y) {
    float a = x * 17 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f17(float x; float y) {
    float a = x * 18 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f18(float x; float y) {
    float a = x * 19 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f19(float x; float y) {
    float a = x * 20 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f20(float x; float y) {
    float a = x * 21 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f21(float x; float y) {
    float a = x * 22 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f22(float x; float y) {
    float a = x * 23 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f23(float x; float y) {
    float a = x * 24 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f24(float x; float y) {
    float a = x * 25 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f25(float x; float y) {
    float a = x * 26 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f26(float x; float y) {
    float a = x * 27 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f27(float x; float y) {
    float a = x * 28 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f28(float x; float y) {
    float a = x * 29 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f29(float x; float y) {
    float a = x * 30 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f30(float x; float y) {
    float a = x * 31 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f31(float x; float y) {
    float a = x * 32 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f32(float x; float y) {
    float a = x * 33 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f33(float x; float y) {
    float a = x * 34 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f34(float x; float y) {
    float a = x * 35 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f35(float x; float y) {
    float a = x * 36 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f36(float x; float y) {
    float a = x * 37 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f37(float x; float y) {
    float a = x * 38 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f38(float x; float y) {
    float a = x * 39 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f39(float x; float y) {
    float a = x * 40 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f40(float x; float y) {
    float a = x * 41 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f41(float x; float y) {
    float a = x * 42 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f42(float x; float y) {
    float a = x * 43 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f43(float x; float y) {
    float a = x * 44 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f44(float x; float y) {
    float a = x * 45 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f45(float x; float y) {
    float a = x * 46 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f46(float x; float y) {
    float a = x * 47 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f47(float x; float y) {
    float a = x * 48 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f48(float x; float y) {
    float a = x * 49 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f49(float x; float y) {
    float a = x * 50 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f50(float x; float y) {
    float a = x * 51 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f51(float x; float y) {
    float a = x * 52 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f52(float x; float y) {
    float a = x * 53 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f53(float x; float y) {
    float a = x * 54 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f54(float x; float y) {
    float a = x * 55 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f55(float x; float y) {
    float a = x * 56 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f56(float x; float y) {
    float a = x * 57 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f57(float x; float y) {
    float a = x * 58 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f58(float x; float y) {
    float a = x * 59 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f59(float x; float y) {
    float a = x * 60 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f60(float x; float y) {
    float a = x * 61 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f61(float x; float y) {
    float a = x * 62 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f62(float x; float y) {
    float a = x * 63 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f63(float x; float y) {
    float a = x * 64 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f64(float x; float y) {
    float a = x * 65 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f65(float x; float y) {
    float a = x * 66 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f66(float x; float y) {
    float a = x * 67 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f67(float x; float y) {
    float a = x * 68 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f68(float x; float y) {
    float a = x * 69 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f69(float x; float y) {
    float a = x * 70 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f70(float x; float y) {
    float a = x * 71 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f71(float x; float y) {
    float a = x * 72 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f72(float x; float y) {
    float a = x * 73 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f73(float x; float y) {
    float a = x * 74 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f74(float x; float y) {
    float a = x * 75 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f75(float x; float y) {
    float a = x * 76 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f76(float x; float y) {
    float a = x * 77 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f77(float x; float y) {
    float a = x * 78 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f78(float x; float y) {
    float a = x * 79 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f79(float x; float y) {
    float a = x * 80 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f80(float x; float y) {
    float a = x * 81 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f81(float x; float y) {
    float a = x * 82 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f82(float x; float y) {
    float a = x * 83 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f83(float x; float y) {
    float a = x * 84 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f84(float x; float y) {
    float a = x * 85 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f85(float x; float y) {
    float a = x * 86 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f86(float x; float y) {
    float a = x * 87 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f87(float x; float y) {
    float a = x * 88 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f88(float x; float y) {
    float a = x * 89 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f89(float x; float y) {
    float a = x * 90 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f90(float x; float y) {
    float a = x * 91 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f91(float x; float y) {
    float a = x * 92 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f92(float x; float y) {
    float a = x * 93 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f93(float x; float y) {
    float a = x * 94 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f94(float x; float y) {
    float a = x * 95 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f95(float x; float y) {
    float a = x * 96 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f96(float x; float y) {
    float a = x * 97 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f97(float x; float y) {
    float a = x * 98 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f98(float x; float y) {
    float a = x * 99 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f99(float x; float y) {
    float a = x * 100 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f100(float x; float y) {
    float a = x * 101 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f101(float x; float y) {
    float a = x * 102 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f102(float x; float y) {
    float a = x * 103 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f103(float x; float y) {
    float a = x * 104 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f104(float x; float y) {
    float a = x * 105 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f105(float x; float y) {
    float a = x * 106 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f106(float x; float y) {
    float a = x * 107 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f107(float x; float y) {
    float a = x * 108 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f108(float x; float y) {
    float a = x * 109 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f109(float x; float y) {
    float a = x * 110 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f110(float x; float y) {
    float a = x * 111 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f111(float x; float y) {
    float a = x * 112 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f112(float x; float y) {
    float a = x * 113 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f113(float x; float y) {
    float a = x * 114 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f114(float x; float y) {
    float a = x * 115 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f115(float x; float y) {
    float a = x * 116 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f116(float x; float y) {
    float a = x * 117 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f117(float x; float y) {
    float a = x * 118 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f118(float x; float y) {
    float a = x * 119 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
float f119(float x; float y) {
    float a = x * 120 + y;
    float b = sin(a) * cos(y) + mod(a, 3);
    if (a > b) { a = a - b; } else { a = b - a; }
    return a + b * 0.5;
}
surface big(float Kd = .5; color c = 1) {
    float acc = 0;
    acc += f0(s, t) * 0.0010;
    acc += f1(s, t) * 0.0020;
    acc += f2(s, t) * 0.0030;
    acc += f3(s, t) * 0.0040;
    acc += f4(s, t) * 0.0050;
    acc += f5(s, t) * 0.0060;
    acc += f6(s, t) * 0.0070;
    acc += f7(s, t) * 0.0080;
    acc += f8(s, t) * 0.0090;
    acc += f9(s, t) * 0.0100;
    acc += f10(s, t) * 0.0110;
    acc += f11(s, t) * 0.0120;
    acc += f12(s, t) * 0.0130;
    acc += f13(s, t) * 0.0140;
    acc += f14(s, t) * 0.0150;
    acc += f15(s, t) * 0.0160;
    acc += f16(s, t) * 0.0170;
    acc += f17(s, t) * 0.0180;
    acc += f18(s, t) * 0.0190;
    acc += f19(s, t) * 0.0200;
    acc += f20(s, t) * 0.0210;
    acc += f21(s, t) * 0.0220;
    acc += f22(s, t) * 0.0230;
    acc += f23(s, t) * 0.0240;
    acc += f24(s, t) * 0.0250;
    acc += f25(s, t) * 0.0260;
    acc += f26(s, t) * 0.0270;
    acc += f27(s, t) * 0.0280;
    acc += f28(s, t) * 0.0290;
    acc += f29(s, t) * 0.0300;
    acc += f30(s, t) * 0.0310;
    acc += f31(s, t) * 0.0320;
    acc += f32(s, t) * 0.0330;
    acc += f33(s, t) * 0.0340;
    acc += f34(s, t) * 0.0350;
    acc += f35(s, t) * 0.0360;
    acc += f36(s, t) * 0.0370;
    acc += f37(s, t) * 0.0380;
    acc += f38(s, t) * 0.0390;
    acc += f39(s, t) * 0.0400;
    acc += f40(s, t) * 0.0410;
    acc += f41(s, t) * 0.0420;
    acc += f42(s, t) * 0.0430;
    acc += f43(s, t) * 0.0440;
    acc += f44(s, t) * 0.0450;
    acc += f45(s, t) * 0.0460;
    acc += f46(s, t) * 0.0470;
    acc += f47(s, t) * 0.0480;
    acc += f48(s, t) * 0.0490;
    acc += f49(s, t) * 0.0500;
    acc += f50(s, t) * 0.0510;
    acc += f51(s, t) * 0.0520;
    acc += f52(s, t) * 0.0530;
    acc += f53(s, t) * 0.0540;
    acc += f54(s, t) * 0.0550;
    acc += f55(s, t) * 0.0560;
    acc += f56(s, t) * 0.0570;
    acc += f57(s, t) * 0.0580;
    acc += f58(s, t) * 0.0590;
    acc += f59(s, t) * 0.0600;
    acc += f60(s, t) * 0.0610;
    acc += f61(s, t) * 0.0620;
    acc += f62(s, t) * 0.0630;
    acc += f63(s, t) * 0.0640;
    acc += f64(s, t) * 0.0650;
    acc += f65(s, t) * 0.0660;
    acc += f66(s, t) * 0.0670;
    acc += f67(s, t) * 0.0680;
    acc += f68(s, t) * 0.0690;
    acc += f69(s, t) * 0.0700;
    acc += f70(s, t) * 0.0710;
    acc += f71(s, t) * 0.0720;
    acc += f72(s, t) * 0.0730;
    acc += f73(s, t) * 0.0740;
    acc += f74(s, t) * 0.0750;
    acc += f75(s, t) * 0.0760;
    acc += f76(s, t) * 0.0770;
    acc += f77(s, t) * 0.0780;
    acc += f78(s, t) * 0.0790;
    acc += f79(s, t) * 0.0800;
    acc += f80(s, t) * 0.0810;
    acc += f81(s, t) * 0.0820;
    acc += f82(s, t) * 0.0830;
    acc += f83(s, t) * 0.0840;
    acc += f84(s, t) * 0.0850;
    acc += f85(s, t) * 0.0860;
    acc += f86(s, t) * 0.0870;
    acc += f87(s, t) * 0.0880;
    acc += f88(s, t) * 0.0890;
    acc += f89(s, t) * 0.0900;
    acc += f90(s, t) * 0.0910;
    acc += f91(s, t) * 0.0920;
    acc += f92(s, t) * 0.0930;
    acc += f93(s, t) * 0.0940;
    acc += f94(s, t) * 0.0950;
    acc += f95(s, t) * 0.0960;
    acc += f96(s, t) * 0.0970;
    acc += f97(s, t) * 0.0980;
    acc += f98(s, t) * 0.0990;
    acc += f99(s, t) * 0.1000;
    acc += f100(s, t) * 0.1010;
    acc += f101(s, t) * 0.1020;
    acc += f102(s, t) * 0.1030;
    acc += f103(s, t) * 0.1040;
    acc += f104(s, t) * 0.1050;
    acc += f105(s, t) * 0.1060;
    acc += f106(s, t) * 0.1070;
    acc += f107(s, t) * 0.1080;
    acc += f108(s, t) * 0.1090;
    acc += f109(s, t) * 0.1100;
    acc += f110(s, t) * 0.1110;
    acc += f111(s, t) * 0.1120;
    acc += f112(s, t) * 0.1130;
    acc += f113(s, t) * 0.1140;
    acc += f114(s, t) * 0.1150;
    acc += f115(s, t) * 0.1160;
    acc += f116(s, t) * 0.1170;
    acc += f117(s, t) * 0.1180;
    acc += f118(s, t) * 0.1190;
    acc += f119(s, t) * 0.1200;
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    acc = acc * 0.999 + 0.001 * (s + t);
    Ci = Kd * c * acc; }
