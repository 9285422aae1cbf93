"""Newton's method for the static problem, in Numba, with no allocation: the API's equilibrium and
the native FMUs' initialisation run this one solver.

``lu_solve`` is Gaussian elimination with partial pivoting (what LAPACK's dgesv does);
``newton_into`` iterates ``tangent.residual_and_jacobian_into`` until the largest residual force is
below ``tol`` (N), each step scaled down to at most ``lim`` per unknown.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .tangent import residual_and_jacobian_into


@njit(cache=True)
def lu_solve(a: np.ndarray, b: np.ndarray) -> bool:
    """Solve a x = b in place (``a`` is overwritten by its LU factors, ``b`` by x); False when
    ``a`` is singular or not finite."""
    n = b.size
    for k in range(n):
        p = k
        big = abs(a[k, k])
        for i in range(k + 1, n):
            if abs(a[i, k]) > big:
                big = abs(a[i, k])
                p = i
        if not (big > 0.0 and math.isfinite(big)):
            return False
        if p != k:
            for j in range(n):
                a[k, j], a[p, j] = a[p, j], a[k, j]
            b[k], b[p] = b[p], b[k]
        for i in range(k + 1, n):
            f = a[i, k] / a[k, k]
            if f != 0.0:
                for j in range(k + 1, n):
                    a[i, j] -= f * a[k, j]
                b[i] -= f * b[k]
    for k in range(n - 1, -1, -1):
        s = b[k]
        for j in range(k + 1, n):
            s -= a[k, j] * b[j]
        b[k] = s / a[k, k]
    return True


@njit(cache=True)
def newton_into(x: np.ndarray, lim: np.ndarray, tol: float, max_iter: int, h: np.ndarray,
                q0: np.ndarray, solve: np.ndarray, n_h: int, free_vref: bool, p_target: float,
                vref0: float, v_scale: float, xs: np.ndarray, seat_state: np.ndarray, free: np.ndarray,
                mass: np.ndarray, imass: np.ndarray, jg: np.ndarray, jl: np.ndarray, ties: np.ndarray,
                cps: np.ndarray, opt: np.ndarray, strands: np.ndarray | None, mus: np.ndarray | None,
                tissue: np.ndarray | None, iap: np.ndarray, seat: np.ndarray | None, f: np.ndarray,
                jac: np.ndarray, jl_w: np.ndarray, iap_w: np.ndarray, scratch: np.ndarray,
                dx: np.ndarray) -> float:
    """Newton's method on the static residual from ``x`` (updated in place). Returns the largest
    residual (N) at the last iterate: below ``tol`` when it converged, else the last one (or NaN
    for a singular Jacobian). The arrays after ``seat`` are work (``f`` (m,), ``jac`` (m, n),
    ``jl_w`` and ``iap_w`` shaped as ``jl`` and ``iap``, ``scratch`` of
    ``tangent.jacobian_scratch(n, m)``, ``dx`` (n,))."""
    res = math.inf
    for _ in range(max_iter):
        residual_and_jacobian_into(x, h, q0, solve, n_h, free_vref, False, p_target, vref0, v_scale, xs,
                                   seat_state, free, mass, imass, jg, jl, ties, cps, opt, strands, mus,
                                   tissue, iap, seat, f, jac, jl_w, iap_w, scratch)
        res = 0.0
        for i in range(f.size):
            a = abs(f[i])
            if a > res or math.isnan(a):  # a NaN stays
                res = a
        if res < tol:
            return res
        for i in range(f.size):
            dx[i] = -f[i]
        if not lu_solve(jac, dx):
            return math.nan
        ratio = 0.0
        for i in range(dx.size):
            r = abs(dx[i]) / lim[i]
            if r > ratio:
                ratio = r
        if ratio > 1.0:
            for i in range(dx.size):
                dx[i] /= ratio
        for i in range(dx.size):
            x[i] += dx[i]
    return res
