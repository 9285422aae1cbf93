"""Newton's method for the static problem, in Numba, with no allocation: the API's equilibrium and
the native FMUs' initialisation run this one solver.

``lu_factor``/``lu_apply`` are Gaussian elimination with partial pivoting (what LAPACK's
dgetrf/dgetrs do); ``newton_into`` iterates until the largest residual force is below ``tol`` (N),
each step scaled down to at most ``lim`` per unknown. It is Newton's method with the Jacobian kept
while it serves (the chord method, as implicit finite-element codes keep their stiffness matrix):
a Jacobian (``tangent.residual_and_jacobian_into``, 2 n + 1 force evaluations) and its LU factors
serve the steps that follow, each one force evaluation and two triangular solves, as long as each
step shrinks the largest residual to at most ``CHORD_CONTRACTION`` of the one before (for a step
cut short by ``lim`` to a fraction s of its length, to 1 - (1 - CHORD_CONTRACTION) s: half the
reduction of the linear model). Otherwise the Jacobian is computed anew: where the iterate stands
after a step of a fresh Jacobian, and, after a step of a kept one, where that step started (it is
taken back). So the iterates are those of Newton's method wherever a kept Jacobian does not serve,
and where it converges it converges to the same equilibrium: the test is the residual, whatever
the Jacobian.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .tangent import residual_and_jacobian_into, residual_into

#: a kept Jacobian serves while each of its steps shrinks the largest residual to this fraction of
#: the one before or less (a fresh Newton step converges quadratically near the root)
CHORD_CONTRACTION = 0.5
#: steps one Jacobian serves at most
CHORD_STEPS = 12


@njit(cache=True)
def lu_factor(a: np.ndarray, piv: np.ndarray) -> bool:
    """LU factors of the square ``a`` in place, with partial pivoting: P a = L U, L unit lower
    (below the diagonal), U upper, the row swapped with row k at step k in ``piv[k]`` (floats).
    False when ``a`` is singular or not finite."""
    n = a.shape[0]
    for k in range(n):
        p = k
        big = abs(a[k, k])
        for i in range(k + 1, n):
            if abs(a[i, k]) > big:
                big = abs(a[i, k])
                p = i
        if not (big > 0.0 and math.isfinite(big)):
            return False
        piv[k] = p
        if p != k:
            for j in range(n):
                a[k, j], a[p, j] = a[p, j], a[k, j]
        for i in range(k + 1, n):
            a[i, k] /= a[k, k]
            f = a[i, k]
            if f != 0.0:
                for j in range(k + 1, n):
                    a[i, j] -= f * a[k, j]
    return True


@njit(cache=True)
def lu_apply(a: np.ndarray, piv: np.ndarray, b: np.ndarray) -> None:
    """Solve a x = b in place in ``b``, with ``a`` and ``piv`` from ``lu_factor``."""
    n = b.size
    for k in range(n):  # the row swaps first, in order: the factors are those of P a
        p = int(piv[k])
        if p != k:
            b[k], b[p] = b[p], b[k]
    for k in range(n):
        for i in range(k + 1, n):
            b[i] -= a[i, k] * b[k]
    for k in range(n - 1, -1, -1):
        s = b[k]
        for j in range(k + 1, n):
            s -= a[k, j] * b[j]
        b[k] = s / a[k, k]


@njit(cache=True, nogil=True)
def newton_into(x: np.ndarray, lim: np.ndarray, tol: float, max_iter: int, h: np.ndarray,
                q0: np.ndarray, solve: np.ndarray, n_h: int, free_vref: bool, p_target: float,
                vref0: float, v_scale: float, xs: np.ndarray, seat_state: np.ndarray, free: np.ndarray,
                mass: np.ndarray, imass: np.ndarray, jg: np.ndarray, jl: np.ndarray, ties: np.ndarray,
                cps: np.ndarray, opt: np.ndarray, strands: np.ndarray | None, mus: np.ndarray | None,
                tissue: np.ndarray | None, iap: np.ndarray, seat: np.ndarray | None, f: np.ndarray,
                jac: np.ndarray, jl_w: np.ndarray, iap_w: np.ndarray, scratch: np.ndarray,
                dx: np.ndarray) -> float:
    """Newton's method on the static residual from ``x`` (updated in place), with the Jacobian kept
    while it serves (see the module docstring). Returns the largest residual (N) at the last
    iterate: below ``tol`` when it converged, else the last one (or NaN for a singular Jacobian).
    ``max_iter``: the most Jacobians computed. The arrays after ``seat`` are work (``f`` (m,),
    ``jac`` (m, n), ``jl_w`` and ``iap_w`` shaped as ``jl`` and ``iap``, ``scratch`` of
    ``tangent.jacobian_scratch(n, m)``, ``dx`` (n,)). Runs without the GIL."""
    n = x.size
    piv = scratch[scratch.size - n:]
    res = math.inf
    frac = 1.0  # the fraction of its full length the last step took (the rest beyond ``lim``)
    jacobians = 0
    kept = 0  # steps taken with the factors held; 0: none held
    while True:
        if kept == 0:
            if jacobians == max_iter:
                return res
            residual_and_jacobian_into(x, h, q0, solve, n_h, free_vref, False, p_target, vref0, v_scale,
                                       xs, seat_state, free, mass, imass, jg, jl, ties, cps, opt, strands,
                                       mus, tissue, iap, seat, f, jac, jl_w, iap_w, scratch)
            jacobians += 1
        else:
            residual_into(x, q0, solve, n_h, free_vref, p_target, vref0, v_scale, xs, seat_state, free,
                          mass, imass, jg, jl, ties, cps, opt, strands, mus, tissue, iap, seat, f, jl_w,
                          iap_w, scratch)
        last = res
        res = 0.0
        for i in range(f.size):
            a = abs(f[i])
            if a > res or math.isnan(a):  # a NaN stays
                res = a
        if res < tol:
            return res
        if kept > 0 and not res <= (1.0 - (1.0 - CHORD_CONTRACTION) * frac) * last:
            if kept > 1:  # the step of a kept Jacobian: taken back
                for i in range(dx.size):
                    x[i] -= dx[i]
                res = last
            kept = 0
            continue
        if kept == CHORD_STEPS:
            kept = 0
            continue
        if kept == 0 and not lu_factor(jac, piv):
            return math.nan
        for i in range(f.size):
            dx[i] = -f[i]
        lu_apply(jac, piv, dx)
        ratio = 0.0
        for i in range(dx.size):
            r = abs(dx[i]) / lim[i]
            if r > ratio:
                ratio = r
        frac = 1.0
        if ratio > 1.0:
            frac = 1.0 / ratio
            for i in range(dx.size):
                dx[i] /= ratio
        for i in range(dx.size):
            x[i] += dx[i]
        kept += 1
