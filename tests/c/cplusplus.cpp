// The generated header must be usable from C++ (extern "C" guards).
#include "whipple.h"

int main()
{
    whipple_parameters p = whipple_benchmark();
    double m[4], c1[4], k0[4], k2[4];
    whipple_canonical(&p, m, c1, k0, k2);
    return m[0] > 0.0 ? 0 : 1;
}
