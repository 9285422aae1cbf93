"""Muscle activation states and their optimisation (brief sections 4 and 7).

States: ``none`` (no active muscle; the passive tissue and the IAP remain), ``relaxed`` and
``tensed`` (named, per subject, ``data/activation_states.csv``), and custom (11 values in 0-1, a
list or a dict keyed by group). The study's own M50 states (``muscle_activations.csv``, seed Tables
9 and 10) are available as ``relaxed-study`` and ``tensed-study``.

Optimisation (brief section 7). Setup: the ``standing`` model (sacrum fixed, the rest free in the
sagittal plane) under gravity, abdomen pressurised to the 933 Pa baseline first. Constraints: torso
CG AP displacement within 3 mm of the reference posture, T12/L1 compression below 5237 N.
- relaxed: minimise sum(a^2), start 0.15, bounds [0.001, 0.25];
- tensed: maximise the sum of the muscle forces, start 0.01, bounds [0.001, 1].
The seed evaluated the constraints after 30 ms of its finite-element model under gravity; in a
lumped model the torso moves far less than 3 mm in 30 ms whatever the activations (its pitch
period is about a second), which would leave the constraint inactive. They are evaluated here at
the static equilibrium the same loading settles to, the posture the seated runs start from.
The optimiser is scipy.optimize.minimize (SLSQP) with finite-difference gradients.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .data import read_table
from .equilibrium import EquilibriumError, _forces, static_equilibrium
from .layout import GROUPS, J_T12L1, NG, OUT_FZ, OUT_IAP, OUT_MUSCLE, SACRUM, T11
from .model import MuscleParameters, build_model
from .subjects import get_subject

STATES = ("none", "relaxed", "tensed")
STUDY_STATES = ("relaxed-study", "tensed-study")
#: Optimisation constraints (brief section 7).
TORSO_AP_LIMIT = 3.0e-3
T12L1_LIMIT = 5237.0
RELAXED = dict(x0=0.15, lower=0.001, upper=0.25)
TENSED = dict(x0=0.01, lower=0.001, upper=1.0)


class ActivationError(ValueError):
    """An activation state that does not exist or activations outside 0-1."""


def _study_states() -> dict[str, np.ndarray]:
    rows = read_table("muscle_activations")
    order = {r["variable"].replace("ACT", ""): r for r in rows}
    return {k: np.array([float(order[g][k]) for g in GROUPS]) for k in ("relaxed", "tensed")}


def _named_states() -> dict[tuple[str, str], np.ndarray]:
    out = {}
    for r in read_table("activation_states"):
        out[(r["subject"], r["state"])] = np.array([float(r[g]) for g in GROUPS])
    return out


def activation_targets(state, subject="M50") -> np.ndarray:
    """The 11 target activations of ``state`` for ``subject``.

    ``state``: ``none``, ``relaxed``, ``tensed``, ``relaxed-study``, ``tensed-study`` (M50, the
    seed's values), a sequence of 11 values or a dict {group: value} (missing groups 0); values
    must lie in 0-1.
    """
    subj = get_subject(subject)
    if isinstance(state, str):
        key = state.strip().lower()
        if key == "none":
            return np.zeros(NG)
        if key in STUDY_STATES:
            return _study_states()[key.split("-")[0]].copy()
        if key in STATES:
            named = _named_states()
            if (subj.name, key) not in named:
                raise ActivationError(f"no {key} state for {subj.name} in activation_states.csv")
            return named[(subj.name, key)].copy()
        raise ActivationError(f"unknown activation state {state!r}: accepted "
                              f"{', '.join(STATES + STUDY_STATES)}, or 11 values in 0-1 "
                              f"(groups {', '.join(GROUPS)})")
    if isinstance(state, dict):
        unknown = set(state) - set(GROUPS)
        if unknown:
            raise ActivationError(f"unknown muscle groups {sorted(unknown)}: accepted {', '.join(GROUPS)}")
        a = np.array([float(state.get(g, 0.0)) for g in GROUPS])
    else:
        a = np.asarray(state, dtype=float).ravel()
        if a.shape != (NG,):
            raise ActivationError(f"a custom activation needs {NG} values (groups {', '.join(GROUPS)}), "
                                  f"got {a.size}")
    bad = [(GROUPS[i], float(x)) for i, x in enumerate(a) if not (math.isfinite(x) and 0.0 <= x <= 1.0)]
    if bad:
        g, x = bad[0]
        raise ActivationError(f"activation of {g} = {x!r} outside the accepted range 0-1")
    return a


def state_label(state) -> str:
    return state if isinstance(state, str) else "custom"


@dataclass
class PostureCheck:
    """Static posture of the standing model at an activation."""

    activations: np.ndarray
    torso_dx: float  # torso CG AP displacement from the reference posture (m)
    t12l1: float  # T12/L1 compression (N)
    iap: float  # Pa
    forces: np.ndarray  # group tensions (N)
    ok: bool


def standing_model(subject="M50", muscle_params: MuscleParameters = MuscleParameters()):
    """The optimisation model (standing, sacrum fixed), with its IAP baseline equilibrated."""
    m = build_model(subject, "standing", muscles=True, iap=True, activation=np.zeros(NG),
                    muscle_params=muscle_params)
    q, m = static_equilibrium(m)
    return m, q


def posture(model, a, q_start=None) -> PostureCheck:
    """Static equilibrium of the (baseline-equilibrated) standing ``model`` at activations ``a``."""
    m = model.with_targets(np.asarray(a, dtype=float))
    try:
        q, m = static_equilibrium(m, baseline=False, q_start=q_start)
    except EquilibriumError:
        return PostureCheck(np.asarray(a), math.inf, math.inf, math.nan, np.full(NG, math.nan), False)
    _, out = _forces(m, q, m.jl, m.iap)
    dx = (q[3 * T11] - model.q_ref[3 * T11]) - (q[3 * SACRUM] - model.q_ref[3 * SACRUM])
    return PostureCheck(np.asarray(a), float(dx), float(out[OUT_FZ + J_T12L1]), float(out[OUT_IAP]),
                        out[OUT_MUSCLE:OUT_MUSCLE + NG].copy(), True)


@dataclass
class OptimisationResult:
    subject: str
    state: str
    activations: np.ndarray
    check: PostureCheck
    baseline_iap: float
    success: bool
    message: str
    evaluations: int

    def to_json(self) -> dict:
        c = self.check
        return {
            "subject": self.subject,
            "state": self.state,
            "activations": {g: float(a) for g, a in zip(GROUPS, self.activations)},
            "T12L1_compression_N": c.t12l1,
            "torso_dx_mm": c.torso_dx * 1e3,
            "iap_Pa": c.iap,
            "iap_change_Pa": c.iap - self.baseline_iap,
            "muscle_force_N": {g: float(f) for g, f in zip(GROUPS, c.forces)},
            "sum_muscle_force_N": float(np.sum(c.forces)),
            "constraints": {"torso_dx_limit_mm": TORSO_AP_LIMIT * 1e3, "T12L1_limit_N": T12L1_LIMIT,
                            "met": bool(abs(c.torso_dx) <= TORSO_AP_LIMIT * 1.0001
                                        and c.t12l1 <= T12L1_LIMIT)},
            "success": self.success,
            "message": self.message,
            "evaluations": self.evaluations,
        }


def optimise(subject="M50", state: str = "relaxed", muscle_params: MuscleParameters = MuscleParameters(),
             maxiter: int = 200) -> OptimisationResult:
    """Optimise the ``relaxed`` or ``tensed`` state of ``subject`` (see the module docstring)."""
    from scipy.optimize import minimize

    if state not in ("relaxed", "tensed"):
        raise ActivationError(f"unknown state {state!r} to optimise: accepted relaxed, tensed")
    subj = get_subject(subject)
    model, q0 = standing_model(subj, muscle_params)
    base = posture(model, np.zeros(NG), q0)
    cfg = RELAXED if state == "relaxed" else TENSED
    cache: dict[bytes, PostureCheck] = {}
    q_last = [q0]

    def check(a) -> PostureCheck:
        key = np.round(a, 12).tobytes()
        if key not in cache:
            c = posture(model, np.clip(a, 0.0, 1.0), q_last[0])
            cache[key] = c
        return cache[key]

    # scaling: forces in kN for the tensed objective; displacement in mm
    if state == "relaxed":
        def objective(a):
            return float(np.sum(a * a))
    else:
        f0 = max(float(np.sum(posture(model, np.ones(NG) * 0.5, q0).forces)), 1.0)

        def objective(a):
            c = check(a)
            return -float(np.sum(c.forces)) / f0 if c.ok else 10.0

    def con_dx_lo(a):
        c = check(a)
        return (TORSO_AP_LIMIT - c.torso_dx) * 1e3 if c.ok else -10.0

    def con_dx_hi(a):
        c = check(a)
        return (TORSO_AP_LIMIT + c.torso_dx) * 1e3 if c.ok else -10.0

    def con_t12(a):
        c = check(a)
        return (T12L1_LIMIT - c.t12l1) / 1e3 if c.ok else -10.0

    x0 = np.full(NG, cfg["x0"])
    res = minimize(objective, x0, method="SLSQP", bounds=[(cfg["lower"], cfg["upper"])] * NG,
                   constraints=[{"type": "ineq", "fun": con_dx_lo}, {"type": "ineq", "fun": con_dx_hi},
                                {"type": "ineq", "fun": con_t12}],
                   options={"maxiter": maxiter, "ftol": 1e-10, "eps": 1e-5})
    a = np.clip(res.x, cfg["lower"], cfg["upper"])
    final = posture(model, a, q0)
    return OptimisationResult(subj.name, state, a, final, base.iap, bool(res.success), str(res.message),
                              len(cache))


def optimise_all(subjects=("M50", "F50", "F85")) -> list[OptimisationResult]:
    """Optimised relaxed and tensed states of every subject (what activation_states.csv holds)."""
    return [optimise(s, st) for s in subjects for st in ("relaxed", "tensed")]


