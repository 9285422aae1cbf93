"""Static equilibrium of the model under gravity, with the driver at rest.

Newton's method with a finite-difference Jacobian of the same force kernel the integrator uses, so
the equilibrium is exact for the integrated equations (residual forces below 1e-8 N): a run at zero
input then stays flat from t = 0.

Posture hold (seated occupant). The spine's posture (MyoTorso/brief geometry) is an in-vivo posture
under gravity, which muscles and passive tissue hold. A bare osteoligamentous spine cannot hold an
18.94 kg torso whose CG sits 4.6 cm anterior of T11 (it flexes by tens of degrees; Crisco and Panjabi
1992 found the bare lumbar spine buckles under ~90 N). With ``hold_posture`` the vertebral pitches
stay at the anatomical posture and the unknowns are instead the rest angles of the seven bending
laws: the joints then carry the static flexion moments at the anatomical posture, the axial and
shear deformations and the pelvis pitch settle freely under gravity, and the equilibrium is checked
for stability (positive-definite tangent stiffness, geometric stiffness of gravity included).
"""
from __future__ import annotations

import dataclasses

import numpy as np
from numba import njit

from .dynamics import evaluate
from .layout import (
    ISEAT, NSEAT, NMC, NPRONY, CP_KN, IACT, IP_AREA, IP_ON, IP_PREF, IP_VREF, IXS, JL_PHI0, NG, NJ, NOUT, NQ, NSTATE, NWORK, OPT_G, OUT_IAP, SACRUM,
    ITIS_L,
)
from .model import Model
from .tissue import column_length
from seats.elements import static_displacement
from seats.parameters import SP_MASS


class EquilibriumError(RuntimeError):
    """The static solve did not converge, or the equilibrium is unstable."""


def rest_states(model: Model, q: np.ndarray) -> np.ndarray:
    """The extra states (layout IXS...) at rest: activations at their targets, Prony branches
    relaxed, the tissue columns' lengths at ``q``, the seat at its static displacement."""
    xs = np.zeros(NSTATE - IXS)
    xs[ISEAT - IXS:ISEAT - IXS + NSEAT] = model.seat_state()
    xs[IACT - IXS:IACT - IXS + NG] = model.targets
    for k in range(model.tissue.shape[0]):
        xs[ITIS_L - IXS + k] = column_length(q, model.tissue, k)
    return xs


def _forces(model: Model, q: np.ndarray, jl: np.ndarray, iap: np.ndarray) -> tuple:
    acc = np.zeros(NQ)
    out = np.zeros(NOUT)
    mass, imass, jg, _, ties, cps, opt, strands, mus, tissue, iap0, seat = model.arrays
    xs = rest_states(model, q)
    evaluate(q, np.zeros(NQ), np.zeros(4), 0.0, xs[:NG], xs[NG:NG + 2 * NPRONY], np.zeros(NMC), True,
             model.seat_state(), mass, imass, jg, jl, ties, cps, opt, strands, mus, tissue,
             None if iap0 is None else iap, seat, acc, out, np.empty(NWORK))
    return acc * model.mass, out


@njit(cache=True)
def _residual(x, q0, solve, n_h, free_vref, p_target, vref0, v_scale, xs, seat_state, free, mass,
              imass, jg, jl, ties, cps, opt, strands, mus, tissue, iap, seat, r, q, jl_w, iap_w):
    """Residual of the static problem at the unknowns ``x`` into ``r``: net generalized forces on the
    free DOF (N, N m), then the IAP error (Pa) when the reference volume is an unknown. ``x`` holds
    the positions ``q[solve]``, then ``n_h`` bending rest angles (posture hold), then the V_ref
    offset (mm of cavity height)."""
    n_q = solve.size
    q[:] = q0
    for i in range(n_q):
        q[solve[i]] = x[i]
    jl_w[:, :] = jl
    for j in range(n_h):
        jl_w[j, JL_PHI0] = x[n_q + j]
    acc = np.zeros(NQ)
    out = np.zeros(NOUT)
    v0 = np.zeros(NQ)
    iap_w[:] = iap
    if free_vref:
        iap_w[IP_VREF] = vref0 + x[n_q + n_h] * v_scale
    evaluate(q, v0, np.zeros(4), 0.0, xs[:NG], xs[NG:NG + 2 * NPRONY], np.zeros(NMC), True,
             seat_state, mass, imass, jg, jl_w, ties, cps, opt, strands, mus, tissue, iap_w, seat,
             acc, out, np.empty(NWORK))
    for i in range(free.size):
        r[i] = acc[free[i]] * mass[free[i]]
    if free_vref:
        r[free.size] = out[OUT_IAP] - p_target


@njit(cache=True)
def _residual_and_jacobian(x, h, q0, solve, n_h, free_vref, p_target, vref0, v_scale, xs, seat_state,
                           free, mass, imass, jg, jl, ties, cps, opt, strands, mus, tissue, iap, seat):
    """The residual at ``x`` and its Jacobian by central differences of steps ``h``: one call for
    a whole Newton iteration (2 n + 1 force evaluations, no Python between them)."""
    m = free.size + (1 if free_vref else 0)
    n = x.size
    f = np.zeros(m)
    jac = np.zeros((m, n))
    rp = np.zeros(m)
    rm = np.zeros(m)
    q = np.zeros(NQ)
    jl_w = jl.copy()
    iap_w = iap.copy()
    _residual(x, q0, solve, n_h, free_vref, p_target, vref0, v_scale, xs, seat_state, free, mass,
              imass, jg, jl, ties, cps, opt, strands, mus, tissue, iap, seat, f, q, jl_w, iap_w)
    xw = x.copy()
    for c in range(n):
        xw[c] = x[c] + h[c]
        _residual(xw, q0, solve, n_h, free_vref, p_target, vref0, v_scale, xs, seat_state, free,
                  mass, imass, jg, jl, ties, cps, opt, strands, mus, tissue, iap, seat, rp, q, jl_w,
                  iap_w)
        xw[c] = x[c] - h[c]
        _residual(xw, q0, solve, n_h, free_vref, p_target, vref0, v_scale, xs, seat_state, free,
                  mass, imass, jg, jl, ties, cps, opt, strands, mus, tissue, iap, seat, rm, q, jl_w,
                  iap_w)
        xw[c] = x[c]
        for i in range(m):
            jac[i, c] = (rp[i] - rm[i]) / (2.0 * h[c])
    return f, jac


def generalized_forces(model: Model, q: np.ndarray, jl: np.ndarray | None = None) -> np.ndarray:
    """Net generalized force (N, N, N m per body) at rest at positions ``q``; zero on fixed DOF."""
    return _forces(model, q, model.jl if jl is None else jl, model.iap)[0]


def stiffness_matrix(model: Model, q: np.ndarray, idx: np.ndarray | None = None,
                     h: float = 1e-8) -> np.ndarray:
    """Tangent stiffness -dF/dq on the DOF ``idx`` (default: the free DOF), central differences."""
    if idx is None:
        idx = np.flatnonzero(model.free > 0)
    idx = np.asarray(idx, dtype=np.int64)
    _, jac = _residual_and_jacobian(q[idx].copy(), np.full(len(idx), h), q.copy(), idx, 0, False,
                                    0.0, 0.0, 0.0, rest_states(model, q), model.seat_state(), idx,
                                    *_arrays(model))
    return -jac


def _arrays(model: Model) -> tuple:
    # the IAP array is passed even for the bare spine (None there): the kernel reads it only with
    # the musculature
    mass, imass, jg, _, ties, cps, opt, strands, mus, tissue, _, seat = model.arrays
    return (mass, imass, jg, model.jl, ties, cps, opt, strands, mus, tissue, model.iap, seat)


def _newton(iterate, x: np.ndarray, lim: np.ndarray, tol: float, max_iter: int) -> tuple:
    """Newton's method; ``iterate(x)`` returns the residual and its Jacobian. Steps are scaled
    down to at most ``lim`` per unknown. Returns the solution and the Jacobian there."""
    res = np.inf
    for _ in range(max_iter):
        f, jac = iterate(x)
        res = float(np.max(np.abs(f)))
        if res < tol:
            return x, jac
        dx = -np.linalg.solve(jac, f)
        ratio = float(np.max(np.abs(dx) / lim))
        if ratio > 1.0:
            dx /= ratio
        x = x + dx
    raise EquilibriumError(f"static equilibrium did not converge: residual {res:.3g} N")


def static_equilibrium(model: Model, hold_posture: bool | None = None, tol: float = 1e-8,
                       max_iter: int = 80, baseline: bool = True,
                       q_start: np.ndarray | None = None) -> tuple[np.ndarray, Model]:
    """Static equilibrium under gravity: positions (3 NB) and the model it holds for.

    ``hold_posture`` (default: on for the seated bare spine, off with the musculature, whose
    activations hold the posture) keeps the anatomical vertebral pitches and solves for the bending
    rest angles instead (see the module docstring). With the intra-abdominal pressure on, the
    baseline is equilibrated first: with no active muscle, the reference volume V_ref is solved so
    that the pressure at rest equals the baseline (933 Pa), and the model returned carries that V_ref
    for every activation (``baseline=False`` skips that step for a model that carries it already).
    ``q_start``: a starting guess (default: the reference posture). Raises ``EquilibriumError`` when
    the residual does not fall below ``tol`` (N) or when the tangent stiffness at the solution is
    not stable.
    """
    if hold_posture is None:
        hold_posture = len(model.cps) > 0 and not model.muscles
    if model.seat is not None and q_start is None:
        # the seat carries the occupant's weight and its own: the pan settles first, the occupant
        # with it (gravity is uniform, so the occupant's equilibrium moves down with the pan)
        load = (model.total_mass + model.seat[SP_MASS]) * model.opt[OPT_G]
        s0 = static_displacement(model.seat, load)
        model = dataclasses.replace(model, seat_s0=s0)
        q_start = model.q_ref.copy()
        sink = model.total_mass * model.opt[OPT_G] / float(np.sum(model.cps[:, CP_KN]))
        q_start[1::3] += (s0 - sink) * model.free[1::3]
    if baseline and model.iap[IP_ON] != 0.0:
        baseline = model.with_targets(np.zeros(NG))
        _, base = _solve(baseline, hold_posture, tol, max_iter, free_vref=True, q_start=q_start)
        iap = model.iap.copy()
        iap[IP_VREF] = base.iap[IP_VREF]
        model = dataclasses.replace(model, iap=iap)
    return _solve(model, hold_posture, tol, max_iter, free_vref=False, q_start=q_start)


def _solve(model: Model, hold_posture: bool, tol: float, max_iter: int,
           free_vref: bool, q_start: np.ndarray | None = None) -> tuple[np.ndarray, Model]:
    q0 = model.q_ref.copy() if q_start is None else q_start.copy()
    free = np.flatnonzero(model.free > 0)
    if len(free) == 0 and not free_vref:
        return q0, model
    if len(model.cps) and q_start is None:
        # start with the occupant sunk evenly into the seat contact by its weight
        sink = model.total_mass * model.opt[OPT_G] / float(np.sum(model.cps[:, CP_KN]))
        q0[1::3] -= sink * model.free[1::3]
    if hold_posture:
        held = np.array([3 * b + 2 for b in range(SACRUM + 1, SACRUM + 1 + NJ)])
        solve = np.array([i for i in free if i not in set(held)], dtype=int)
    else:
        held = np.zeros(0, dtype=int)
        solve = free
    n_q = len(solve)
    n_h = len(held)
    p_target = model.iap[IP_PREF] if free_vref else 0.0
    v_scale = model.iap[IP_AREA] * 1e-3  # volume of 1 mm of cavity height (m^3)

    def unpack(x):
        q = q0.copy()
        q[solve] = x[:n_q]
        jl = model.jl.copy()
        if hold_posture:
            jl[:, JL_PHI0] = x[n_q:n_q + n_h]
        iap = model.iap
        if free_vref:
            iap = iap.copy()
            iap[IP_VREF] = model.iap[IP_VREF] + x[n_q + n_h] * v_scale
        return q, jl, iap

    x0 = np.concatenate([q0[solve], np.zeros(n_h), np.zeros(1 if free_vref else 0)])
    lim = np.concatenate([np.where(solve % 3 == 2, 0.035, 2e-3), np.full(n_h, 0.035),
                          np.full(1 if free_vref else 0, 5.0)])
    hstep = np.concatenate([np.full(n_q, 1e-9), np.full(n_h, 1e-9), np.full(1 if free_vref else 0, 1e-6)])
    xs = rest_states(model, q0)
    args = (q0, solve.astype(np.int64), n_h, free_vref, p_target, float(model.iap[IP_VREF]), v_scale, xs,
            model.seat_state(), free.astype(np.int64)) + _arrays(model)
    x, _ = _newton(lambda x: _residual_and_jacobian(x, hstep, *args), x0, lim, tol, max_iter)
    q, jl, iap = unpack(x)
    solved = dataclasses.replace(model, jl=jl, iap=iap)
    if len(free):
        k = stiffness_matrix(solved, q)
        if model.muscles:
            ev = np.linalg.eigvals(k).real  # muscle forces are not conservative
        else:
            ev = np.linalg.eigvalsh(0.5 * (k + k.T))
        if np.min(ev) <= 0.0:
            raise EquilibriumError(
                f"the static posture is unstable (smallest tangent stiffness eigenvalue {np.min(ev):.3g})")
    return q, solved
