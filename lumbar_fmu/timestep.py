"""The model's default internal step, from the stability limit of the explicit integrator.

As explicit finite-element codes do with their critical time step, the step follows from the model:
linearise the equations at the static equilibrium of the model with every joint law at its stiffest
tangent (no toe in the compressive law, the L5/S1 bending law at its reference stiffness), build the
one-step amplification matrix of the integrator (``integrator.py``: velocity Verlet with the
second-order velocity estimate in the dampers), find the largest step whose spectral radius stays at
or below 1, and take a safety fraction of it, rounded down to a step that divides 1 ms.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .layout import JL_KB, JL_KB0, JL_TOE, NG, NMC, NOUT, NPRONY, NQ, NWORK
from .model import Model

#: Fraction of the critical step used by default. *Chosen*: 0.5, the margin explicit codes keep
#: (LS-DYNA's default scale factor is 0.9 of a conservative element estimate) plus room for the
#: nonlinear stiffening beyond the linearisation.
SAFETY = 0.5
#: Steps offered (s): they divide 1 ms, so a 1 ms communication step is a whole number of steps.
NICE_STEPS = (1e-4, 5e-5, 4e-5, 2.5e-5, 2e-5, 1e-5, 5e-6, 4e-6, 2.5e-6, 2e-6, 1e-6)


def _stiffest(model: Model) -> Model:
    jl = model.jl.copy()
    jl[:, JL_TOE] = 0.0
    jl[:, JL_KB0] = jl[:, JL_KB]
    return dataclasses.replace(model, jl=jl)


def linearised(model: Model, q: np.ndarray, h: float = 1e-8) -> tuple[np.ndarray, ...]:
    """(M, K, C) on the free DOF at positions ``q``, at rest: mass, stiffness, damping matrices."""
    from .dynamics import evaluate
    from .equilibrium import rest_states

    idx = np.flatnonzero(model.free > 0)
    n = len(idx)
    k = np.zeros((n, n))
    c = np.zeros((n, n))

    xs = rest_states(model, q)

    def force(qq, vv):
        acc = np.zeros(NQ)
        evaluate(qq, vv, np.zeros(4), 0.0, xs[:NG], xs[NG:NG + 2 * NPRONY], np.zeros(NMC), True,
                 model.seat_state(), *model.arrays, acc,
                 np.zeros(NOUT), np.empty(NWORK))
        return (acc * model.mass)[idx]

    zero = np.zeros(NQ)
    for col, i in enumerate(idx):
        dq = np.zeros(NQ)
        dq[i] = h
        k[:, col] = -(force(q + dq, zero) - force(q - dq, zero)) / (2 * h)
        dv = np.zeros(NQ)
        dv[i] = 1e-6
        c[:, col] = -(force(q, dv) - force(q, -dv)) / 2e-6
    return np.diag(model.mass[idx]), k, c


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
    from .equilibrium import static_equilibrium

    q, stiff = static_equilibrium(_stiffest(model))
    m, k, c = linearised(stiff, q)

    def radius(dt):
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
    """The default internal step: the largest of ``NICE_STEPS`` within SAFETY x critical step."""
    limit = SAFETY * critical_step(model)
    for s in NICE_STEPS:
        if s <= limit:
            return s
    return NICE_STEPS[-1]


