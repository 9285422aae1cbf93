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

from .dynamics import evaluate
from .layout import CP_KN, JL_PHI0, NJ, NOUT, NQ, NWORK, OPT_G, SACRUM
from .model import Model


class EquilibriumError(RuntimeError):
    """The static solve did not converge, or the equilibrium is unstable."""


def generalized_forces(model: Model, q: np.ndarray, jl: np.ndarray | None = None) -> np.ndarray:
    """Net generalized force (N, N, N m per body) at rest at positions ``q``; zero on fixed DOF."""
    acc = np.zeros(NQ)
    out = np.zeros(NOUT)
    mass, free, jg, jl0, ties, cps, opt = model.arrays
    evaluate(q, np.zeros(NQ), np.zeros(4), 0.0, mass, free, jg, jl0 if jl is None else jl, ties,
             cps, opt, acc, out, np.empty(NWORK))
    return acc * model.mass


def stiffness_matrix(model: Model, q: np.ndarray, idx: np.ndarray | None = None,
                     h: float = 1e-8) -> np.ndarray:
    """Tangent stiffness -dF/dq on the DOF ``idx`` (default: the free DOF), central differences."""
    if idx is None:
        idx = np.flatnonzero(model.free > 0)
    k = np.zeros((len(idx), len(idx)))
    for c, i in enumerate(idx):
        qp = q.copy()
        qm = q.copy()
        qp[i] += h
        qm[i] -= h
        k[:, c] = -(generalized_forces(model, qp)[idx] - generalized_forces(model, qm)[idx]) / (2 * h)
    return k


def _newton(residual, x: np.ndarray, lim: np.ndarray, tol: float, max_iter: int,
            h: np.ndarray) -> np.ndarray:
    res = np.inf
    for _ in range(max_iter):
        f = residual(x)
        res = float(np.max(np.abs(f)))
        if res < tol:
            return x
        jac = np.zeros((len(f), len(x)))
        for c in range(len(x)):
            xp = x.copy()
            xm = x.copy()
            xp[c] += h[c]
            xm[c] -= h[c]
            jac[:, c] = (residual(xp) - residual(xm)) / (2.0 * h[c])
        dx = -np.linalg.solve(jac, f)
        ratio = float(np.max(np.abs(dx) / lim))
        if ratio > 1.0:
            dx /= ratio
        x = x + dx
    raise EquilibriumError(f"static equilibrium did not converge: residual {res:.3g} N")


def static_equilibrium(model: Model, hold_posture: bool | None = None, tol: float = 1e-8,
                       max_iter: int = 80) -> tuple[np.ndarray, Model]:
    """Static equilibrium under gravity: positions (3 NB) and the model it holds for.

    ``hold_posture`` (default: on when the model has a seat contact) keeps the anatomical vertebral
    pitches and solves for the bending rest angles instead (see the module docstring); the model
    returned then carries those rest angles. Raises ``EquilibriumError`` when the residual does not
    fall below ``tol`` (N) or when the tangent stiffness at the solution is not positive definite.
    """
    if hold_posture is None:
        hold_posture = len(model.cps) > 0
    q0 = model.q_ref.copy()
    free = np.flatnonzero(model.free > 0)
    if len(free) == 0:
        return q0, model
    if len(model.cps):
        # start with the occupant sunk evenly into the seat contact by its weight
        sink = model.total_mass * model.opt[OPT_G] / float(np.sum(model.cps[:, CP_KN]))
        q0[1::3] -= sink * model.free[1::3]
    jl = model.jl.copy()
    if hold_posture:
        held = np.array([3 * b + 2 for b in range(SACRUM + 1, SACRUM + 1 + NJ)])
        solve = np.array([i for i in free if i not in set(held)])
    else:
        held = np.zeros(0, dtype=int)
        solve = free
    n_q = len(solve)

    def unpack(x):
        q = q0.copy()
        q[solve] = x[:n_q]
        jl_x = jl.copy()
        if hold_posture:
            jl_x[:, JL_PHI0] = x[n_q:]
        return q, jl_x

    def residual(x):
        q, jl_x = unpack(x)
        return generalized_forces(model, q, jl_x)[free]

    x0 = np.concatenate([q0[solve], np.zeros(len(held))])
    lim = np.concatenate([np.where(solve % 3 == 2, 0.035, 2e-3), np.full(len(held), 0.035)])
    hstep = np.concatenate([np.full(n_q, 1e-9), np.full(len(held), 1e-9)])
    x = _newton(residual, x0, lim, tol, max_iter, hstep)
    q, jl_x = unpack(x)
    solved = dataclasses.replace(model, jl=jl_x)
    k = stiffness_matrix(solved, q)
    ev = np.linalg.eigvalsh(0.5 * (k + k.T))
    if ev[0] <= 0.0:
        raise EquilibriumError(
            f"the static posture is unstable (smallest tangent stiffness eigenvalue {ev[0]:.3g})")
    return q, solved
