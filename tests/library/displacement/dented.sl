/* dented - dents measured in a named space, through displace.h. */
#include "displace.h"

displacement dented(float Km = 0.05, freq = 4; string dispspace = "shader";
                    float truedisp = 1)
{
    point PP = transform("shader", P) * freq;
    float dent = pow(abs(snoise(PP)), 3);
    float d = Displace(normalize(N), dispspace, -Km * dent, truedisp);
}
