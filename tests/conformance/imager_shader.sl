// expect: Ci = 0 0 0
imager t(float gain = 2) { Ci = Ci * gain; }
