"""Planar rigid-body helpers shared by the kernels: rotations of body-frame vectors."""
from __future__ import annotations

import math

import numpy as np
from numba import njit

FAST = {"contract", "arcp", "nsz", "reassoc"}  # no nnan/ninf: the integrator checks finiteness


@njit(cache=True, inline="always", fastmath=FAST)
def cos_sin(x: float) -> tuple[float, float]:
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
def rotate(x: float, z: float, c: float, s: float) -> tuple[float, float]:
    """World vector of the body-frame vector (x, z) on a body with pitch cos c, sin s."""
    return x * c + z * s, -x * s + z * c


@njit(cache=True, inline="always")
def apply_pair(acc: np.ndarray, ba: int, rax: float, raz: float, bb: int, rbx: float, rbz: float,
               fx: float, fz: float) -> None:
    """Add to the generalized forces ``acc`` the world force (fx, fz) on body ``ba`` at its world
    lever (rax, raz), and the opposite force on body ``bb`` at (rbx, rbz): a two-point element."""
    acc[3 * ba] += fx
    acc[3 * ba + 1] += fz
    acc[3 * ba + 2] += raz * fx - rax * fz
    acc[3 * bb] -= fx
    acc[3 * bb + 1] -= fz
    acc[3 * bb + 2] -= rbz * fx - rbx * fz
