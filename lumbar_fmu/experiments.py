"""The seed study's experiments (brief section 9): the potted osteoligamentous spine.

T12 fixed in translation and rotation, the sacrum driven axially by d(t) = D sin^2(pi t / T),
0 <= t <= T = 24 ms, no AP motion or rotation; L1-L5 free in the sagittal plane; no muscles, no
IAP, no torso mass. Sub-failure: D = 3 mm. Failure: the calibrated D that reaches the seed's
T12/L1 peak of 4809 N. Strain energy E = integral of F_T12L1 dd over the sacral displacement.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import constants as C
from .core import Simulation
from .layout import (
    CONTRACT_JOINTS, J_T12L1, JOINT_NAMES, NJ, NOUT, OUT_DRIVER_Z, OUT_ENERGY, OUT_FX, OUT_FZ,
    OUT_MY, TR_ENERGY_AT_PEAK, TR_PEAK_FX, TR_PEAK_FZ, TR_PEAK_MY, TR_T_FZ,
)
from .model import JointParameters
from .options import Occupant
from .risk import t12l1_risk
from .subjects import get_subject

CASES = ("subfailure", "failure")


def sacral_acceleration(t: np.ndarray, peak: float, duration: float = C.POTTED_PULSE_DURATION,
                        dt: float | None = None) -> np.ndarray:
    """d''(t) of d = D sin^2(pi t/T) (m/s^2). At the jump at t = T a node takes the mean of the two
    one-sided values, so the trapezoidal integration of the driver is second order across it."""
    w = 2.0 * np.pi / duration
    a = np.where(t < duration, 0.5 * peak * w * w * np.cos(w * t), 0.0)
    if dt is not None:
        a = np.where(np.abs(t - duration) < 0.5 * dt, 0.25 * peak * w * w, a)
    return a


@dataclass
class ExperimentResult:
    """Histories and peaks of one potted-spine run. Loads in N and N m; time in s."""

    case: str
    subject: str
    activation: str
    peak_displacement: float  # m
    time: np.ndarray
    displacement: np.ndarray  # sacral displacement (m)
    fz: np.ndarray  # (n, NJ) kernel joint order
    fx: np.ndarray
    my: np.ndarray
    energy: np.ndarray  # J
    peak_fz: np.ndarray
    t_fz: np.ndarray
    peak_fx: np.ndarray
    peak_my: np.ndarray
    energy_at_peak: float
    status: int

    @property
    def t12l1_peak(self) -> float:
        return float(self.peak_fz[J_T12L1])

    @property
    def risk(self) -> float:
        return float(t12l1_risk(self.t12l1_peak, self.subject))

    def to_json(self) -> dict:
        idx = {n: i for i, n in enumerate(JOINT_NAMES)}
        return {
            "experiment": "sacral-displacement",
            "case": self.case,
            "subject": self.subject,
            "activation": self.activation,
            "peak_displacement_mm": self.peak_displacement * 1e3,
            "peak": {j: {"Fz": float(self.peak_fz[idx[j]]), "t_Fz": float(self.t_fz[idx[j]]),
                         "Fx": float(self.peak_fx[idx[j]]), "My": float(self.peak_my[idx[j]])}
                     for j in CONTRACT_JOINTS if j != "T11T12"},
            "risk": {"T12L1": self.risk, "T12L1_Fz_peak": self.t12l1_peak},
            "energy_at_peak_J": float(self.energy_at_peak),
            "targets": _targets(self.case, self.peak_displacement),
        }


def _targets(case: str, d: float) -> dict:
    if case == "subfailure" and abs(d - C.POTTED_SUBFAILURE_D) < 1e-12:
        return {"T12L1_Fz_peak": C.TARGET_SUBFAILURE_PEAK, "t_Fz_ms": [10.0, 14.0]}
    if case == "failure" and abs(d - C.POTTED_FAILURE_D) < 1e-12:
        return {"T12L1_Fz_peak": C.TARGET_FAILURE_PEAK, "energy_at_peak_J": C.TARGET_FAILURE_ENERGY,
                "risk": C.TARGET_FAILURE_RISK}
    return {}


def sacral_displacement(case: str = "subfailure", peak_mm: float | None = None, subject="M50",
                        activation: str = "none", dt: float = C.DEFAULT_DT["potted"],
                        duration: float = 0.040,
                        joints: JointParameters = JointParameters(),
                        failure_d: float = C.POTTED_FAILURE_D) -> ExperimentResult:
    """Run the potted-spine sacral-displacement experiment.

    ``case``: ``subfailure`` (D = 3 mm) or ``failure`` (the calibrated D); ``peak_mm`` sets D
    directly (mm, 0 < D <= 20). ``activation``: ``none`` is the seed's osteoligamentous spine (no
    torso, muscles or IAP); any other state (relaxed, tensed, ...) adds the musculature and the IAP
    (brief section 9: predictions, not calibrations), preloaded at static equilibrium first.
    """
    if case not in CASES:
        raise ValueError(f"unknown case {case!r}: accepted {', '.join(CASES)}")
    bare = isinstance(activation, str) and activation.strip().lower() == "none"
    if peak_mm is None:
        d = C.POTTED_SUBFAILURE_D if case == "subfailure" else failure_d
    else:
        if not (np.isfinite(peak_mm) and 0.0 < peak_mm <= 20.0):
            raise ValueError(f"peak sacral displacement {peak_mm!r} mm outside the accepted range "
                             "0 < D <= 20 mm")
        d = peak_mm * 1e-3
    if not (np.isfinite(duration) and C.POTTED_PULSE_DURATION <= duration <= 1.0):
        raise ValueError(f"duration {duration!r} s outside the accepted range 0.024-1 s")
    subj = get_subject(subject)
    occ = Occupant(subj.name, "none" if bare else activation, muscles=not bare, iap=not bare)
    sim = Simulation(occ.model("potted", joints=joints), dt)
    n = int(round(duration / dt))
    t = np.arange(n + 1) * dt
    ain = np.zeros((n + 1, 2))
    ain[:, 0] = sacral_acceleration(t, d, dt=dt)
    rec = np.zeros((n, NOUT))
    status = sim.advance(ain, rec=rec)
    rec = np.vstack([sim.static_out, rec])
    tr = sim.track
    return ExperimentResult(
        case=case, subject=subj.name, activation=occ.label, peak_displacement=d, time=t,
        displacement=rec[:, OUT_DRIVER_Z], fz=rec[:, OUT_FZ:OUT_FZ + NJ], fx=rec[:, OUT_FX:OUT_FX + NJ],
        my=rec[:, OUT_MY:OUT_MY + NJ], energy=rec[:, OUT_ENERGY],
        peak_fz=tr[TR_PEAK_FZ:TR_PEAK_FZ + NJ].copy(), t_fz=tr[TR_T_FZ:TR_T_FZ + NJ].copy(),
        peak_fx=tr[TR_PEAK_FX:TR_PEAK_FX + NJ].copy(), peak_my=tr[TR_PEAK_MY:TR_PEAK_MY + NJ].copy(),
        energy_at_peak=float(tr[TR_ENERGY_AT_PEAK]), status=status)
