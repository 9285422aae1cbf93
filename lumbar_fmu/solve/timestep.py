"""The model's default internal step, from the stability limit of the explicit integrator.

As explicit finite-element codes do with their critical time step, the step follows from the model:
linearise the equations at the static equilibrium of the model with every joint law at its stiffest
tangent (no toe in the compressive law, the L5/S1 bending law at its reference stiffness), build the
one-step amplification matrix of the integrator (``kernels/integrator.py``: velocity Verlet with the
second-order velocity estimate in the dampers), find the largest step whose spectral radius stays at
or below 1, and take a safety fraction of it, rounded down to a step that divides 1 ms.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from ..kernels.layout import JL_KB, JL_KB0, JL_TOE
from ..model.assembly import Model
from ..parameters.constants import NICE_STEPS, STEP_SAFETY
from .equilibrium import static_equilibrium
from .tangent import damping_matrix, stiffness_matrix


def _stiffest(model: Model) -> Model:
    jl = model.jl.copy()
    jl[:, JL_TOE] = 0.0
    jl[:, JL_KB0] = jl[:, JL_KB]
    return dataclasses.replace(model, jl=jl)


def linearised(model: Model, q: np.ndarray) -> tuple[np.ndarray, ...]:
    """(M, K, C) on the free DOF at positions ``q``, at rest: mass, stiffness, damping matrices."""
    idx = np.flatnonzero(model.free > 0)
    return np.diag(model.mass[idx]), stiffness_matrix(model, q, idx), damping_matrix(model, q, idx)


def amplification(m: np.ndarray, k: np.ndarray, c: np.ndarray, dt: float) -> np.ndarray:
    """One-step matrix of the integrator on (x, v) for M x'' + C x' + K x = 0."""
    n = m.shape[0]
    mi = np.diag(1.0 / np.diag(m))
    a_x, a_v = -mi @ k, -mi @ c
    eye = np.eye(n)
    zero = np.zeros((n, n))
    h = 0.5 * dt
    acc = np.block([a_x, a_v])  # a_n as a row-block map of (x, v)
    vh = np.block([zero, eye]) + h * acc
    x1 = np.block([eye, zero]) + dt * vh
    vp = np.block([zero, eye]) + dt * acc
    a1 = a_x @ x1 + a_v @ vp
    v1 = vh + h * a1
    return np.vstack([x1, v1])


def critical_step(model: Model) -> float:
    """Largest step (s) for which the linearised integrator is stable (spectral radius <= 1).

    Linearised at the static equilibrium of the model with its stiffest joint tangents.
    """
    q, stiff = static_equilibrium(_stiffest(model))
    m, k, c = linearised(stiff, q)

    def radius(dt: float):
        return float(np.max(np.abs(np.linalg.eigvals(amplification(m, k, c, dt)))))

    lo, hi = 1e-7, 1e-7
    while radius(hi) <= 1.0 + 1e-9 and hi < 1e-2:
        lo, hi = hi, hi * 2.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if radius(mid) <= 1.0 + 1e-9:
            lo = mid
        else:
            hi = mid
    return lo


def default_step(model: Model) -> float:
    """The default internal step: the largest of ``NICE_STEPS`` within STEP_SAFETY x the critical
    step."""
    limit = STEP_SAFETY * critical_step(model)
    for s in NICE_STEPS:
        if s <= limit:
            return s
    return NICE_STEPS[-1]
