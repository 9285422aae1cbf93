"""Static equilibrium of the model under gravity, with the driver at rest.

Newton's method with a finite-difference Jacobian of the same force kernel the integrator uses, so
the equilibrium is exact for the integrated equations (residual forces below 1e-8 N): a run at zero
input then stays flat from t = 0.

Posture hold (seated occupant). The spine's posture (MyoTorso/Cox geometry) is an in-vivo posture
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
import math

import numpy as np
from numba import njit

from seats.elements import static_displacement
from seats.parameters import SP_MASS

from ..errors import EquilibriumError
from ..kernels.backrest import place_backrest
from ..kernels.layout import (
    CP_KN, IP_AREA, IP_ON, IP_PREF, IP_VREF, JL_PHI0, NG, NJ, OPT_BACK_ON, OPT_BACK_X0, OPT_G, SACRUM,
)
from ..model.assembly import Model
from .newton import newton_into
from .tangent import jacobian_scratch, kernel_arrays, rest_states, stiffness_matrix

__all__ = ["EquilibriumError", "rest_states", "static_equilibrium"]


def static_equilibrium(model: Model, hold_posture: bool | None = None, tol: float = 1e-8,
                       max_iter: int = 80, baseline: bool = True,
                       q_start: np.ndarray | None = None) -> tuple[np.ndarray, Model]:
    """Static equilibrium under gravity (``upright_equilibrium``) without the backrest, which then
    carries nothing at rest; an occupant with a backrest that has no such rest (its CG behind the
    ischia, or a posture its muscles do not hold) leans on it instead: the equilibrium is solved
    again with the backrest touching the back at the reference posture (``leaning``)."""
    try:
        return upright_equilibrium(model, hold_posture, tol, max_iter, baseline, q_start)
    except EquilibriumError:
        if not (model.opt[OPT_BACK_ON] != 0.0 and math.isnan(model.opt[OPT_BACK_X0])):
            raise
    return upright_equilibrium(leaning(model), hold_posture, tol, max_iter, baseline, q_start)


def leaning(model: Model) -> Model:
    """``model`` with its backrest placed at the reference posture, its gap behind the back."""
    opt = model.opt.copy()
    place_backrest(model.q_ref, opt)
    return dataclasses.replace(model, opt=opt)


def upright_equilibrium(model: Model, hold_posture: bool | None = None, tol: float = 1e-8,
                        max_iter: int = 80, baseline: bool = True,
                        q_start: np.ndarray | None = None) -> tuple[np.ndarray, Model]:
    """Static equilibrium under gravity: positions (3 NB) and the model it holds for.

    ``hold_posture`` (default: on for the seated bare spine, off with the musculature, whose
    activations hold the posture) keeps the anatomical vertebral pitches and solves for the bending
    rest angles instead (see the module docstring). With the intra-abdominal pressure on, the
    baseline is equilibrated first: with no active muscle, the reference volume V_ref is solved so
    that the pressure at rest equals the baseline (933 Pa), and the model returned carries that V_ref
    for every activation (``baseline=False`` skips that step for a model that carries it already),
    and the equilibrium at the model's activation is then solved from the baseline's posture (a
    few Newton steps away, where the reference posture is tens of step limits away). A body that
    has no rest without active muscle takes the baseline at its own activation.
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
        try:
            qb, base = _solve(model.with_targets(np.zeros(NG)), hold_posture, tol, max_iter, free_vref=True,
                              q_start=q_start)
        except EquilibriumError:
            # a body that cannot rest without active muscle (a torso CG far behind its nominal
            # place): the baseline is equilibrated at rest at the model's own activation instead
            qb, base = _solve(model, hold_posture, tol, max_iter, free_vref=True, q_start=q_start)
        iap = model.iap.copy()
        iap[IP_VREF] = base.iap[IP_VREF]
        model = dataclasses.replace(model, iap=iap)
        q_start = qb
    return _solve(model, hold_posture, tol, max_iter, free_vref=False, q_start=q_start)


@njit(cache=True)
def settle_into_seat(q0: np.ndarray, free: np.ndarray, total_mass: float, sum_kn: float, g: float) -> None:
    """Start the static problem with the occupant sunk evenly into the seat contact by its weight
    (``q0`` in place; ``sum_kn``: the contact points' total normal stiffness, N/m)."""
    sink = total_mass * g / sum_kn
    for b in range(q0.size // 3):
        q0[3 * b + 1] -= sink * free[3 * b + 1]


def static_problem(model: Model, hold_posture: bool, free_vref: bool) -> tuple:
    """The unknowns of the static problem: (solve, n_h, lim, hstep): the position DOF solved for,
    the number of bending rest angles solved instead of the held pitches (``hold_posture``), and
    per unknown the largest Newton step and the finite-difference step (the IAP reference volume
    last when ``free_vref``)."""
    free = np.flatnonzero(model.free > 0)
    if hold_posture:
        held = {3 * b + 2 for b in range(SACRUM + 1, SACRUM + 1 + NJ)}
        solve = np.array([i for i in free if i not in held], dtype=np.int64)
        n_h = NJ
    else:
        solve = free.astype(np.int64)
        n_h = 0
    lim = np.concatenate([np.where(solve % 3 == 2, 0.035, 2e-3), np.full(n_h, 0.035),
                          np.full(1 if free_vref else 0, 5.0)])
    hstep = np.concatenate([np.full(len(solve), 1e-9), np.full(n_h, 1e-9),
                            np.full(1 if free_vref else 0, 1e-6)])
    return solve, n_h, lim, hstep


def _solve(model: Model, hold_posture: bool, tol: float, max_iter: int,
           free_vref: bool, q_start: np.ndarray | None = None) -> tuple[np.ndarray, Model]:
    q0 = model.q_ref.copy() if q_start is None else q_start.copy()
    free = np.flatnonzero(model.free > 0)
    if len(free) == 0 and not free_vref:
        return q0, model
    if len(model.cps) and q_start is None:
        settle_into_seat(q0, model.free, model.total_mass, float(np.sum(model.cps[:, CP_KN])), model.opt[OPT_G])
    solve, n_h, lim, hstep = static_problem(model, hold_posture, free_vref)
    n_q = len(solve)
    p_target = model.iap[IP_PREF] if free_vref else 0.0
    v_scale = model.iap[IP_AREA] * 1e-3  # volume of 1 mm of cavity height (m^3)

    def unpack(x: object):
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
    xs = rest_states(model, q0)
    args = (q0, solve.astype(np.int64), n_h, free_vref, p_target, float(model.iap[IP_VREF]),
            v_scale, xs, model.seat_state(), free.astype(np.int64)) + kernel_arrays(model)
    x = x0.copy()
    m = len(free) + (1 if free_vref else 0)
    res = newton_into(x, lim, tol, max_iter, hstep, *args, np.zeros(m), np.zeros((m, len(x))),
                      model.jl.copy(), model.iap.copy(), np.zeros(jacobian_scratch(len(x), m)),
                      np.zeros(len(x)))
    if not res < tol:
        raise EquilibriumError(f"static equilibrium did not converge: residual {res:.3g} N")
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
