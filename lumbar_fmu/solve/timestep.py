"""The model's internal step, from the stability limit of its explicit integrator.

As explicit finite-element codes do with their critical time step, the step follows from the model:
linearise the equations at the model's static equilibrium with every element at its stiffest
tangent (no toe in the compressive law, the L5/S1 bending law at its reference stiffness, the
passive tissue at its instantaneous modulus), build the integrator's exact linear step map, find the
largest step whose spectral radius stays at or below 1 (the critical step), and keep a safety
fraction of it, rounded down to a step that divides 1 ms.

The step map is that of ``kernels/integrator.py`` exactly: velocity Verlet whose dampers see the
predicted velocity v + dt a_n, a_n the acceleration of the step before (so the state is (x, v, a)),
and whose muscle strands (with the abdominal wall's pull on the IAP) are evaluated every
``MUSCLE_UPDATE_EVERY`` steps and held in between (their held force is a state too). The lagged
damping halves the critical step of undamped Verlet (2 / omega) for this model's stiff, damped
joints.
"""
from __future__ import annotations

import dataclasses
import hashlib

import numpy as np

from .. import checks
from ..errors import InputError
from ..kernels.layout import JL_KB, JL_KB0, JL_TOE, NPRONY, TS_K, TS_KINF
from ..model.assembly import Model
from ..parameters.constants import DT_RANGE, MUSCLE_UPDATE_EVERY, NICE_STEPS, STEP_SAFETY
from .equilibrium import static_equilibrium
from .tangent import damping_matrix, stiffness_matrix


def _stiffest(model: Model) -> Model:
    jl = model.jl.copy()
    jl[:, JL_TOE] = 0.0
    jl[:, JL_KB0] = jl[:, JL_KB]
    tissue = model.tissue.copy()
    tissue[:, TS_KINF] += tissue[:, TS_K:TS_K + NPRONY].sum(axis=1)
    return dataclasses.replace(model, jl=jl, tissue=tissue)


@dataclasses.dataclass(frozen=True)
class Linearised:
    """Mass, and the stiffness and damping split into the part evaluated every step and the part
    held over ``every`` steps (the strands), on the free DOF."""

    m: np.ndarray
    k: np.ndarray
    c: np.ndarray
    k_held: np.ndarray
    c_held: np.ndarray
    every: int


def linearise(model: Model, q: np.ndarray) -> Linearised:
    """The stiffest linearisation of ``model`` at positions ``q`` (its static equilibrium)."""
    stiff = _stiffest(model)
    idx = np.flatnonzero(model.free > 0)
    k, c = stiffness_matrix(stiff, q, idx), damping_matrix(stiff, q, idx)
    if model.strands.shape[0] and MUSCLE_UPDATE_EVERY > 1:
        bare = dataclasses.replace(stiff, strands=stiff.strands[:0])
        ko, co = stiffness_matrix(bare, q, idx), damping_matrix(bare, q, idx)
        return Linearised(np.diag(model.mass[idx]), ko, co, k - ko, c - co, MUSCLE_UPDATE_EVERY)
    zero = np.zeros_like(k)
    return Linearised(np.diag(model.mass[idx]), k, c, zero, zero, 1)


def step_map(lin: Linearised, dt: float) -> np.ndarray:
    """The integrator's linear map over ``lin.every`` steps on the state (x, v, a, held force)."""
    n = lin.m.shape[0]
    mi = 1.0 / np.diag(lin.m)
    ax, av = -mi[:, None] * lin.k, -mi[:, None] * lin.c
    sx, sv = -mi[:, None] * lin.k_held, -mi[:, None] * lin.c_held
    eye, zero = np.eye(n), np.zeros((n, n))
    x, v, a, s = (np.hstack([eye if i == j else zero for j in range(4)]) for i in range(4))
    h = 0.5 * dt
    vh = v + h * a
    x1 = x + dt * vh
    vp = v + dt * a
    total = np.eye(4 * n)
    for i in range(lin.every):
        held = sx @ x1 + sv @ vp if i == lin.every - 1 else s
        a1 = ax @ x1 + av @ vp + held
        total = np.vstack([x1, vh + h * a1, a1, held]) @ total
    return total


def spectral_radius(lin: Linearised, dt: float) -> float:
    """Per-step growth factor of the linearised integrator at step ``dt``."""
    return float(np.max(np.abs(np.linalg.eigvals(step_map(lin, dt))))) ** (1.0 / lin.every)


def physical_growth(lin: Linearised) -> float:
    """The fastest growth rate (1/s, >= 0) of the linearised equations themselves: a posture held by
    non-conservative muscle forces can drift slowly, which is physics, not the integrator."""
    n = lin.m.shape[0]
    mi = 1.0 / np.diag(lin.m)
    a = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-mi[:, None] * (lin.k + lin.k_held), -mi[:, None] * (lin.c + lin.c_held)]])
    return max(0.0, float(np.max(np.linalg.eigvals(a).real)))


def stable(lin: Linearised, dt: float, growth: float | None = None) -> bool:
    """Whether the integrator is stable at ``dt``: its per-step growth no faster than the
    equations' own (exp(growth dt)), within 1e-6."""
    g = physical_growth(lin) if growth is None else growth
    return spectral_radius(lin, dt) <= float(np.exp(g * dt)) * (1.0 + 1e-6)


def _linearised_at_rest(model: Model, q: np.ndarray | None) -> Linearised:
    if q is None:
        q, model = static_equilibrium(model)
    return linearise(model, q)


def critical_step(model: Model, q: np.ndarray | None = None) -> float:
    """Largest step (s) for which the linearised integrator is stable (spectral radius <= 1), at
    the static equilibrium ``q`` of ``model`` (solved when not given)."""
    lin = _linearised_at_rest(model, q)
    g = physical_growth(lin)
    lo, hi = 1e-7, 1e-7
    while stable(lin, hi, g) and hi < 1e-2:
        lo, hi = hi, hi * 2.0
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if stable(lin, mid, g):
            lo = mid
        else:
            hi = mid
    return lo


def _key(model: Model, q: np.ndarray) -> str:
    h = hashlib.sha1()
    for a in (model.mass, model.free, model.jg, model.jl, model.ties, model.cps, model.opt, model.strands,
              model.mus, model.tissue, model.iap, q):
        h.update(np.ascontiguousarray(a, float).tobytes())
    return h.hexdigest()


_STEPS: dict[str, float] = {}


def default_step(model: Model, q: np.ndarray | None = None) -> float:
    """The model's internal step: the largest of ``NICE_STEPS`` within STEP_SAFETY of its critical
    step (it is stable with that margin: the spectral radius at step / STEP_SAFETY is <= 1).
    Remembered per model."""
    if q is None:
        q, model = static_equilibrium(model)
    key = _key(model, q)
    if key not in _STEPS:
        lin = linearise(model, q)
        g = physical_growth(lin)
        _STEPS[key] = next((s for s in NICE_STEPS if stable(lin, s / STEP_SAFETY, g)), NICE_STEPS[-1])
    return _STEPS[key]


def check_step(model: Model, q: np.ndarray, dt: float) -> float:
    """``dt`` if it is an accepted internal step for ``model`` at rest at ``q``: within DT_RANGE and
    within STEP_SAFETY of the critical step; InputError with the bound otherwise."""
    dt = checks.in_range("internal step", dt, *DT_RANGE, "s")
    lin = linearise(model, q)
    if not stable(lin, dt / STEP_SAFETY):
        crit = critical_step(model, q)
        raise InputError(f"internal step {dt:g} s is beyond this model's stable limit of "
                         f"{STEP_SAFETY * crit:.3g} s ({STEP_SAFETY:g} x its critical step {crit:.3g} s "
                         f"at its stiffest tangents); use {default_step(model, q):g} s or less, or the "
                         "default")
    return dt
