"""Planar rigid-body helpers shared by the kernels: rotations of body-frame vectors."""
from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

#: the kernels' fast-math flags: no nnan/ninf (the integrator checks finiteness), and neither
#: reassociation nor contraction, so that the same expression rounds the same in the single-case
#: and the vectorised lane kernels (``lane_dynamics``): where a fused multiply-add pays (the
#: polynomials), it is written out (``fma``)
FAST = {"arcp", "nsz"}


@intrinsic
def fma(typingctx, a, b, c):
    """a b + c rounded once (LLVM's ``llvm.fma``: the FMA instruction where the CPU has it,
    vectorised across lanes as such; libm's fma where it has not)."""
    if not all(isinstance(t, types.Float) for t in (a, b, c)):
        return None
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        d = ir.DoubleType()
        f = builder.module.declare_intrinsic("llvm.fma", [d], ir.FunctionType(d, [d, d, d]))
        return builder.call(f, [context.cast(builder, v, t, types.float64)
                                for v, t in zip(args, signature.args)])

    return sig, codegen


@njit(cache=True, inline="always", fastmath=FAST)
def cos_sin_poly(x: float) -> tuple[float, float]:
    """(cos x, sin x) by Taylor polynomials to x^12 / x^13: error < 1e-15 for |x| < 0.5 rad.
    Branch-free, so that a loop over cases (``lanes``) vectorises it."""
    x2 = x * x
    c = 1.0 / 479001600
    c = fma(x2, c, -1.0 / 3628800)
    c = fma(x2, c, 1.0 / 40320)
    c = fma(x2, c, -1.0 / 720)
    c = fma(x2, c, 1.0 / 24)
    c = fma(x2, c, -0.5)
    c = fma(x2, c, 1.0)
    s = 1.0 / 6227020800
    s = fma(x2, s, -1.0 / 39916800)
    s = fma(x2, s, 1.0 / 362880)
    s = fma(x2, s, -1.0 / 5040)
    s = fma(x2, s, 1.0 / 120)
    s = fma(x2, s, -1.0 / 6)
    s = x * fma(x2, s, 1.0)
    return c, s


#: |pitch| (rad) below which ``cos_sin`` takes the polynomials
POLY_ANGLE = 0.5


@njit(cache=True, inline="always", fastmath=FAST)
def cos_sin(x: float) -> tuple[float, float]:
    """(cos x, sin x): ``cos_sin_poly`` for |x| < POLY_ANGLE (ten times cheaper than the libm
    calls), libm beyond."""
    if abs(x) < POLY_ANGLE:
        return cos_sin_poly(x)
    return math.cos(x), math.sin(x)


@njit(cache=True, inline="always")
def rotate(x: float, z: float, c: float, s: float) -> tuple[float, float]:
    """World vector of the body-frame vector (x, z) on a body with pitch cos c, sin s (each
    component one product and one fused multiply-add)."""
    return fma(x, c, z * s), fma(z, c, -(x * s))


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
