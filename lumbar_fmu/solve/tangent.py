"""The one finite-difference tangent of the force kernel: the residual of the static problem, its
Jacobian by central differences in one Numba call, and from them the tangent stiffness and damping
matrices (the Newton iteration of ``equilibrium``, the linearisation of ``timestep`` and the
stability check share it).

The residual is the net generalized force (N, N, N m) on the free DOF of ``dynamics.evaluate`` at
positions ``q`` and velocities ``v``, with the extra states at rest. Its unknowns ``x``: the
positions ``q[solve]`` (or, with ``velocity``, the velocities ``v[solve]``), then ``n_h`` bending
rest angles (the posture hold of ``equilibrium``), then the IAP reference-volume offset (mm of
cavity height) when ``free_vref``.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from ..kernels.dynamics import evaluate
from ..kernels.layout import (
    IP_VREF, IXS, JL_PHI0, NG, NMC, NOUT, NPRONY, NQ, NSTATE, NWORK,
    OUT_IAP,
)
from ..kernels.integrator import rest_extras
from ..model.assembly import Model


@njit(cache=True)
def _residual(x: np.ndarray, q0: np.ndarray, solve: np.ndarray, n_h: int, free_vref: bool,
              velocity: bool, p_target: float, vref0: float, v_scale: float, xs: np.ndarray,
              seat_state: np.ndarray, free: np.ndarray, mass: np.ndarray, imass: np.ndarray,
              jg: np.ndarray, jl: np.ndarray, ties: np.ndarray, cps: np.ndarray, opt: np.ndarray,
              strands: np.ndarray | None, mus: np.ndarray | None, tissue: np.ndarray | None,
              iap: np.ndarray | None, seat: np.ndarray | None, r: np.ndarray, q: np.ndarray,
              v: np.ndarray, jl_w: np.ndarray, iap_w: np.ndarray, acc: np.ndarray, out: np.ndarray,
              drv: np.ndarray, mc: np.ndarray, work: np.ndarray) -> None:
    """Residual at the unknowns ``x`` into ``r``: net generalized forces on the ``free`` DOF, then
    the IAP error (Pa) when the reference volume is an unknown. The arrays after ``r`` are work."""
    n_q = solve.size
    q[:] = q0
    v[:] = 0.0
    for i in range(n_q):
        if velocity:
            v[solve[i]] = x[i]
        else:
            q[solve[i]] = x[i]
    jl_w[:, :] = jl
    for j in range(n_h):
        jl_w[j, JL_PHI0] = x[n_q + j]
    acc[:] = 0.0
    out[:] = 0.0
    drv[:] = 0.0
    mc[:] = 0.0
    iap_w[:] = iap
    if free_vref:
        iap_w[IP_VREF] = vref0 + x[n_q + n_h] * v_scale
    evaluate(q, v, drv, 0.0, xs[:NG], xs[NG:NG + 2 * NPRONY], mc, True, seat_state, mass, imass, jg,
             jl_w, ties, cps, opt, strands, mus, tissue, iap_w, seat, acc, out, work)
    for i in range(free.size):
        r[i] = acc[free[i]] * mass[free[i]]
    if free_vref:
        r[free.size] = out[OUT_IAP] - p_target


#: scratch floats of ``residual_and_jacobian_into`` beyond its matrices, for ``n`` unknowns and
#: ``m`` residuals: rp, rm (m), x (n), q, v, acc (NQ), out (NOUT), driver (4), cache (NMC), work,
#: then n more for the Newton iteration's pivots (``newton.newton_into``)
def jacobian_scratch(n: int, m: int) -> int:
    return 2 * m + n + 3 * NQ + NOUT + 4 + NMC + NWORK + n


@njit(cache=True, inline="always")
def _scratch_views(scratch: np.ndarray, m: int, n: int) -> tuple:
    """The work arrays in ``scratch`` (layout of ``jacobian_scratch``, the pivots aside): rp, rm, x,
    q, v, acc, out, driver, cache, work."""
    k = 2 * m + n
    o = k + 3 * NQ
    return (scratch[:m], scratch[m:2 * m], scratch[2 * m:k], scratch[k:k + NQ], scratch[k + NQ:k + 2 * NQ],
            scratch[k + 2 * NQ:o], scratch[o:o + NOUT], scratch[o + NOUT:o + NOUT + 4],
            scratch[o + NOUT + 4:o + NOUT + 4 + NMC], scratch[o + NOUT + 4 + NMC:o + NOUT + 4 + NMC + NWORK])


@njit(cache=True)
def residual_and_jacobian(x: np.ndarray, h: np.ndarray, q0: np.ndarray, solve: np.ndarray, n_h: int,
                          free_vref: bool, velocity: bool, p_target: float, vref0: float,
                          v_scale: float, xs: np.ndarray, seat_state: np.ndarray, free: np.ndarray,
                          mass: np.ndarray, imass: np.ndarray, jg: np.ndarray, jl: np.ndarray,
                          ties: np.ndarray, cps: np.ndarray, opt: np.ndarray,
                          strands: np.ndarray | None, mus: np.ndarray | None,
                          tissue: np.ndarray | None, iap: np.ndarray, seat: np.ndarray | None
    ) -> tuple[np.ndarray, np.ndarray]:
    """The residual at ``x`` and its Jacobian by central differences of steps ``h``: one call for a
    whole Newton iteration (2 n + 1 force evaluations, no Python between them)."""
    m = free.size + (1 if free_vref else 0)
    n = x.size
    f = np.zeros(m)
    jac = np.zeros((m, n))
    residual_and_jacobian_into(x, h, q0, solve, n_h, free_vref, velocity, p_target, vref0, v_scale, xs,
                               seat_state, free, mass, imass, jg, jl, ties, cps, opt, strands, mus,
                               tissue, iap, seat, f, jac, jl.copy(), iap.copy(),
                               np.zeros(2 * m + n + 3 * NQ + NOUT + 4 + NMC + NWORK))
    return f, jac


@njit(cache=True)
def residual_and_jacobian_into(x: np.ndarray, h: np.ndarray, q0: np.ndarray, solve: np.ndarray,
                               n_h: int, free_vref: bool, velocity: bool, p_target: float,
                               vref0: float, v_scale: float, xs: np.ndarray, seat_state: np.ndarray,
                               free: np.ndarray, mass: np.ndarray, imass: np.ndarray, jg: np.ndarray,
                               jl: np.ndarray, ties: np.ndarray, cps: np.ndarray, opt: np.ndarray,
                               strands: np.ndarray | None, mus: np.ndarray | None,
                               tissue: np.ndarray | None, iap: np.ndarray, seat: np.ndarray | None,
                               f: np.ndarray, jac: np.ndarray, jl_w: np.ndarray, iap_w: np.ndarray,
                               scratch: np.ndarray) -> None:
    """``residual_and_jacobian`` into ``f`` (m,) and ``jac`` (m, n), with its work arrays given
    (``jl_w``, ``iap_w`` shaped as ``jl``, ``iap``; ``scratch`` of ``jacobian_scratch(n, m)``):
    no allocation."""
    m = f.size
    n = x.size
    rp, rm, xw, q, v, acc, out, drv, mc, work = _scratch_views(scratch, m, n)
    _residual(x, q0, solve, n_h, free_vref, velocity, p_target, vref0, v_scale, xs, seat_state, free,
              mass, imass, jg, jl, ties, cps, opt, strands, mus, tissue, iap, seat, f, q, v, jl_w,
              iap_w, acc, out, drv, mc, work)
    xw[:] = x
    for c in range(n):
        xw[c] = x[c] + h[c]
        _residual(xw, q0, solve, n_h, free_vref, velocity, p_target, vref0, v_scale, xs, seat_state,
                  free, mass, imass, jg, jl, ties, cps, opt, strands, mus, tissue, iap, seat, rp, q,
                  v, jl_w, iap_w, acc, out, drv, mc, work)
        xw[c] = x[c] - h[c]
        _residual(xw, q0, solve, n_h, free_vref, velocity, p_target, vref0, v_scale, xs, seat_state,
                  free, mass, imass, jg, jl, ties, cps, opt, strands, mus, tissue, iap, seat, rm, q,
                  v, jl_w, iap_w, acc, out, drv, mc, work)
        xw[c] = x[c]
        for i in range(m):
            jac[i, c] = (rp[i] - rm[i]) / (2.0 * h[c])


@njit(cache=True)
def residual_into(x: np.ndarray, q0: np.ndarray, solve: np.ndarray, n_h: int, free_vref: bool,
                  p_target: float, vref0: float, v_scale: float, xs: np.ndarray, seat_state: np.ndarray,
                  free: np.ndarray, mass: np.ndarray, imass: np.ndarray, jg: np.ndarray, jl: np.ndarray,
                  ties: np.ndarray, cps: np.ndarray, opt: np.ndarray, strands: np.ndarray | None,
                  mus: np.ndarray | None, tissue: np.ndarray | None, iap: np.ndarray,
                  seat: np.ndarray | None, f: np.ndarray, jl_w: np.ndarray, iap_w: np.ndarray,
                  scratch: np.ndarray) -> None:
    """The residual alone at the positions ``x`` into ``f`` (one force evaluation), with the work
    arrays of ``residual_and_jacobian_into``."""
    _, _, _, q, v, acc, out, drv, mc, work = _scratch_views(scratch, f.size, x.size)
    _residual(x, q0, solve, n_h, free_vref, False, p_target, vref0, v_scale, xs, seat_state, free,
              mass, imass, jg, jl, ties, cps, opt, strands, mus, tissue, iap, seat, f, q, v, jl_w,
              iap_w, acc, out, drv, mc, work)


def kernel_arrays(model: Model) -> tuple:
    """The model's arrays as the residual takes them: the IAP array is passed even for the bare
    spine (the kernel reads it only with the musculature)."""
    mass, imass, jg, _, ties, cps, opt, strands, mus, tissue, _, seat = model.arrays
    return (mass, imass, jg, model.jl, ties, cps, opt, strands, mus, tissue, model.iap, seat)


def rest_states(model: Model, q: np.ndarray) -> np.ndarray:
    """The extra states (layout IXS...) at rest: activations at their targets, Prony branches
    relaxed, the tissue columns' lengths at ``q``, the seat at its static displacement
    (``kernels.integrator.rest_extras``)."""
    xs = np.zeros(NSTATE - IXS)
    rest_extras(xs, model.targets, q, model.tissue, model.seat_state())
    return xs


def _tangent(model: Model, q: np.ndarray, idx: np.ndarray | None, h: float, velocity: bool) -> np.ndarray:
    if idx is None:
        idx = np.flatnonzero(model.free > 0)
    idx = np.asarray(idx, dtype=np.int64)
    x0 = np.zeros(len(idx)) if velocity else q[idx].copy()
    _, jac = residual_and_jacobian(x0, np.full(len(idx), h), q.copy(), idx, 0, False, velocity, 0.0,
                                   0.0, 0.0, rest_states(model, q), model.seat_state(), idx,
                                   *kernel_arrays(model))
    return -jac


def stiffness_matrix(model: Model, q: np.ndarray, idx: np.ndarray | None = None,
                     h: float = 1e-8) -> np.ndarray:
    """Tangent stiffness -dF/dq at rest at ``q`` on the DOF ``idx`` (default: the free DOF)."""
    return _tangent(model, q, idx, h, False)


def damping_matrix(model: Model, q: np.ndarray, idx: np.ndarray | None = None,
                   h: float = 1e-6) -> np.ndarray:
    """Tangent damping -dF/dv at rest at ``q`` on the DOF ``idx`` (default: the free DOF)."""
    return _tangent(model, q, idx, h, True)


def generalized_forces(model: Model, q: np.ndarray, jl: np.ndarray | None = None) -> np.ndarray:
    """Net generalized force (N, N, N m per body) at rest at positions ``q``; zero on fixed DOF."""
    acc, _ = forces_and_outputs(model, q, jl)
    return acc


def forces_and_outputs(model: Model, q: np.ndarray, jl: np.ndarray | None = None) -> tuple:
    """Net generalized forces (times the masses: N, N, N m) and the kernel outputs at rest at ``q``."""
    acc = np.zeros(NQ)
    out = np.zeros(NOUT)
    mass, imass, jg, _, ties, cps, opt, strands, mus, tissue, iap, seat = model.arrays
    xs = rest_states(model, q)
    evaluate(q, np.zeros(NQ), np.zeros(4), 0.0, xs[:NG], xs[NG:NG + 2 * NPRONY], np.zeros(NMC), True,
             model.seat_state(), mass, imass, jg, model.jl if jl is None else jl, ties, cps, opt,
             strands, mus, tissue, iap, seat, acc, out, np.empty(NWORK))
    return acc * model.mass, out
