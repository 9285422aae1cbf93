"""The study's muscle activation optimisation (Cox, chapter 3): the relaxed and tensed states.

Setup: the ``standing`` model (sacrum fixed, the rest free in the sagittal plane) under gravity,
abdomen pressurised to the 933 Pa baseline first. Constraints: torso CG AP displacement within 3 mm
of the reference posture, T12/L1 compression below 5237 N.
- relaxed: minimise sum(a^2), start 0.15, bounds [0.001, 0.25];
- tensed: maximise the sum of the muscle forces, start 0.01, bounds [0.001, 1].
The study evaluated the constraints after 30 ms of its finite-element model under gravity; in a
lumped model the torso moves far less than 3 mm in 30 ms whatever the activations (its pitch
period is about a second), which would leave the constraint inactive. They are evaluated here at
the static equilibrium the same loading settles to, the posture the seated runs start from.
The optimiser is scipy.optimize.minimize (SLSQP) with finite-difference gradients. The states it
finds per subject ship as ``parameters/data/activation_states.csv`` (``tools/optimise_states.py``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ActivationError, EquilibriumError
from ..kernels.layout import J_T12L1, NG, OUT_FZ, OUT_IAP, OUT_MUSCLE, SACRUM, T11
from ..model.assembly import build_model
from ..model.parameter_sets import BodyParameters, JointParameters, MuscleParameters
from ..parameters import constants as C
from ..parameters.anatomy import GROUPS
from ..parameters.subjects import get_subject
from ..solve.equilibrium import static_equilibrium
from ..solve.tangent import forces_and_outputs


@dataclass
class PostureCheck:
    """Static posture of the standing model at an activation."""

    activations: np.ndarray
    torso_dx: float  # torso CG AP displacement from the reference posture (m)
    t12l1: float  # T12/L1 compression (N)
    iap: float  # Pa
    forces: np.ndarray  # group tensions (N)
    ok: bool


def standing_model(subject: "str | int" = "M50", muscle_params: MuscleParameters = MuscleParameters(),
                   body: BodyParameters = BodyParameters(), joints: JointParameters = JointParameters()) -> tuple:
    """The optimisation model (standing, sacrum fixed), with its IAP baseline equilibrated."""
    m = build_model(subject, "standing", muscles=True, iap=True, activation=np.zeros(NG),
                    muscle_params=muscle_params, body=body, joints=joints)
    q, m = static_equilibrium(m)
    return m, q


def posture(model: object, a: np.ndarray, q_start: np.ndarray | None = None) -> PostureCheck:
    """Static equilibrium of the (baseline-equilibrated) standing ``model`` at activations ``a``."""
    m = model.with_targets(np.asarray(a, dtype=float))
    try:
        q, m = static_equilibrium(m, baseline=False, q_start=q_start)
    except EquilibriumError:
        return PostureCheck(np.asarray(a), math.inf, math.inf, math.nan, np.full(NG, math.nan), False)
    _, out = forces_and_outputs(m, q)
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
            "constraints": {"torso_dx_limit_mm": C.TORSO_AP_LIMIT * 1e3,
                            "T12L1_limit_N": C.T12L1_COMPRESSION_LIMIT,
                            "met": bool(abs(c.torso_dx) <= C.TORSO_AP_LIMIT * 1.0001
                                        and c.t12l1 <= C.T12L1_COMPRESSION_LIMIT)},
            "success": self.success,
            "message": self.message,
            "evaluations": self.evaluations,
        }


def optimise(subject: "str | int" = "M50", state: str = "relaxed", muscle_params: MuscleParameters = MuscleParameters(),
             maxiter: int = 200, body: BodyParameters = BodyParameters(),
             joints: JointParameters = JointParameters()) -> OptimisationResult:
    """Optimise the ``relaxed`` or ``tensed`` state of ``subject`` (see the module docstring), for
    the given muscle, body (geometry and mass distribution) and joint parameters."""
    from scipy.optimize import minimize

    if state not in ("relaxed", "tensed"):
        raise ActivationError(f"unknown state {state!r} to optimise: accepted relaxed, tensed")
    subj = get_subject(subject)
    model, q0 = standing_model(subj, muscle_params, body, joints)
    base = posture(model, np.zeros(NG), q0)
    x0, (lower, upper) = ((C.RELAXED_START, C.RELAXED_BOUNDS) if state == "relaxed"
                          else (C.TENSED_START, C.TENSED_BOUNDS))
    cache: dict[bytes, PostureCheck] = {}
    q_last = [q0]

    def check(a: np.ndarray) -> PostureCheck:
        key = np.round(a, 12).tobytes()
        if key not in cache:
            c = posture(model, np.clip(a, 0.0, 1.0), q_last[0])
            cache[key] = c
        return cache[key]

    # scaling: forces in kN for the tensed objective; displacement in mm
    if state == "relaxed":
        def objective(a: np.ndarray):
            return float(np.sum(a * a))
    else:
        f0 = max(float(np.sum(posture(model, np.ones(NG) * 0.5, q0).forces)), 1.0)

        def objective(a: np.ndarray):
            c = check(a)
            return -float(np.sum(c.forces)) / f0 if c.ok else 10.0

    def con_dx_lo(a: np.ndarray):
        c = check(a)
        return (C.TORSO_AP_LIMIT - c.torso_dx) * 1e3 if c.ok else -10.0

    def con_dx_hi(a: np.ndarray):
        c = check(a)
        return (C.TORSO_AP_LIMIT + c.torso_dx) * 1e3 if c.ok else -10.0

    def con_t12(a: np.ndarray):
        c = check(a)
        return (C.T12L1_COMPRESSION_LIMIT - c.t12l1) / 1e3 if c.ok else -10.0

    res = minimize(objective, np.full(NG, x0), method="SLSQP", bounds=[(lower, upper)] * NG,
                   constraints=[{"type": "ineq", "fun": con_dx_lo}, {"type": "ineq", "fun": con_dx_hi},
                                {"type": "ineq", "fun": con_t12}],
                   options={"maxiter": maxiter, "ftol": 1e-10, "eps": 1e-5})
    a = np.clip(res.x, lower, upper)
    final = posture(model, a, q0)
    return OptimisationResult(subj.name, state, a, final, base.iap, bool(res.success), str(res.message),
                              len(cache))
