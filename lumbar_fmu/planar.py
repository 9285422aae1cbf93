"""Planar rigid-body helpers shared by the kernels: rotations of body-frame vectors."""
from __future__ import annotations

import math

from numba import njit

FAST = {"contract", "arcp", "nsz", "reassoc"}  # no nnan/ninf: the integrator checks finiteness


@njit(cache=True, inline="always", fastmath=FAST)
def cos_sin(x):
    """(cos x, sin x): Taylor polynomials to x^12 / x^13 for |x| < 0.5 rad (error < 1e-15, ten
    times cheaper than the libm calls), libm beyond."""
    if abs(x) < 0.5:
        x2 = x * x
        c = 1.0 / 479001600
        c = -1.0 / 3628800 + x2 * c
        c = 1.0 / 40320 + x2 * c
        c = -1.0 / 720 + x2 * c
        c = 1.0 / 24 + x2 * c
        c = -0.5 + x2 * c
        c = 1.0 + x2 * c
        s = 1.0 / 6227020800
        s = -1.0 / 39916800 + x2 * s
        s = 1.0 / 362880 + x2 * s
        s = -1.0 / 5040 + x2 * s
        s = 1.0 / 120 + x2 * s
        s = -1.0 / 6 + x2 * s
        s = x * (1.0 + x2 * s)
        return c, s
    return math.cos(x), math.sin(x)


@njit(cache=True, inline="always")
def rotate(x, z, c, s):
    """World vector of the body-frame vector (x, z) on a body with pitch cos c, sin s."""
    return x * c + z * s, -x * s + z * c
