"""The study's experiments (Cox, chapter 5): the potted spine.

T12 fixed in translation and rotation, the sacrum driven axially by d(t) = D sin^2(pi t / T),
0 <= t <= T = 24 ms, no AP motion or rotation; L1-L5 free in the sagittal plane. Sub-failure:
D = 3 mm. Failure: the calibrated D that reaches the study's T12/L1 peak of 4809 N. Strain energy
E = integral of F_T12L1 dd over the sacral displacement.

- The osteoligamentous spine (activation ``none``, the calibration): no muscles, no IAP, no torso
  mass, T12 fixed at the reference posture.
- The full model (any activation state): the study found its muscle states standing still under
  gravity and "then applied [them] during dynamic loading conditions" (Cox, chapter 7). So the
  run starts from that state: the standing model (sacrum fixed, every other body free, gravity,
  torso, abdomen, musculature and IAP, Cox, chapter 3) is brought to its static equilibrium at
  the activation (the gravity preload), and only then are T12 and T11 fixed where the preload put
  them and the sacrum driven from its place (``assembly.sacral_drive``). Every force is unchanged
  by the switch, so t = 0 is at rest with the joints carrying the gravity preload. Fixing T12 at
  its reference posture instead, without the torso's weight, left the strands that insert on L1-L5
  pulling the lumbar column down away from a T12 held in place: the tensed state then put T12/L1
  in tension (-166 N), which nothing in the study's setup explains.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import checks
from ..analysis.risk import t12l1_risk
from ..analysis.load_paths import load_path_block
from ..analysis.summary import injury_block, joint_block, track_peaks
from ..errors import InputError
from ..kernels.layout import (
    J_T12L1, NJ, NOUT, OUT_DRIVER_Z, OUT_ENERGY, OUT_FX, OUT_FZ, OUT_MY, TR_ENERGY_AT_PEAK,
)
from ..model.assembly import sacral_drive
from ..model.occupant import Occupant
from ..model.parameter_sets import BodyParameters, JointParameters, MuscleParameters
from ..parameters import constants as C
from ..parameters.anatomy import CONTRACT_JOINTS
from ..parameters.subjects import get_subject
from ..solve import disk_cache
from ..solve.cache import cached_simulation
from ..solve.equilibrium import static_equilibrium
from ..solve.inputs import input_table
from ..solve.simulation import Simulation

CASES = ("subfailure", "failure")
#: the joints of the potted spine (T11/T12 sits in the fixture)
POTTED_JOINTS = tuple(j for j in CONTRACT_JOINTS if j != "T11T12")
#: accepted peak sacral displacement (mm) and duration (s)
MAX_PEAK_MM = 20.0
DURATION_RANGE = (C.POTTED_PULSE_DURATION, 1.0)


def sacral_acceleration(t: np.ndarray, peak: float, duration: float = C.POTTED_PULSE_DURATION,
                        dt: float | None = None) -> np.ndarray:
    """d''(t) of d = D sin^2(pi t/T) (m/s^2). At the jump at t = T a node takes the mean of the two
    one-sided values, so the trapezoidal integration of the driver is second order across it."""
    w = 2.0 * np.pi / duration
    a = np.where(t < duration, 0.5 * peak * w * w * np.cos(w * t), 0.0)
    if dt is not None:
        a = np.where(np.abs(t - duration) < 0.5 * dt, 0.25 * peak * w * w, a)
    return a


def sacral_input(peak: float, duration: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Step times and input table of the sacral pulse of ``peak`` (m) over a run of ``duration``."""
    return input_table(lambda t: sacral_acceleration(t, peak, dt=dt), None, duration, dt)


def potted_simulation(occ: Occupant, dt: float | None = None, check_dt: bool = True, *,
                      joints: JointParameters = JointParameters(),
                      muscle_params: MuscleParameters = MuscleParameters(),
                      body: BodyParameters = BodyParameters(), disk: bool = False) -> Simulation:
    """The potted experiment's simulation of ``occ`` at rest (see the module docstring): the bare
    spine as calibrated, or the full model from its gravity preload. ``disk``: the equilibria are
    looked up on disk first, and kept there (``solve.disk_cache``)."""
    if not occ.muscles and not occ.iap:
        return Simulation(occ.model("potted", joints=joints, body=body), dt, check_dt, disk=disk)
    standing = occ.model("standing", joints=joints, muscle_params=muscle_params, body=body)
    if disk:
        q, standing = disk_cache.remembered("standing", (disk_cache.model_digest(standing),),
                                            lambda: static_equilibrium(standing))
    else:
        q, standing = static_equilibrium(standing)
    return Simulation(sacral_drive(standing, q), dt, check_dt, start=q, disk=disk)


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
    track: np.ndarray  # running peaks (layout TR_*)
    status: int
    rec: np.ndarray  # (n, NOUT) every output (layout OUT_*), t = 0 first

    @property
    def peaks(self) -> dict[str, np.ndarray]:
        """Per-joint peaks (``analysis.summary.PEAK_KEYS``, kernel order)."""
        return track_peaks(self.track)

    @property
    def peak_fz(self) -> np.ndarray:
        return self.peaks["Fz"]

    @property
    def t_fz(self) -> np.ndarray:
        return self.peaks["t_Fz"]

    @property
    def energy_at_peak(self) -> float:
        """Strain energy at the T12/L1 peak (J): the integral of F_T12L1 over the sacral displacement."""
        return float(self.track[TR_ENERGY_AT_PEAK])

    @property
    def t12l1_peak(self) -> float:
        return float(self.peak_fz[J_T12L1])

    @property
    def risk(self) -> float:
        return float(t12l1_risk(self.t12l1_peak, self.subject))

    def to_json(self) -> dict:
        """The experiment's JSON form (``lumbar-fmu experiment --json``)."""
        return {
            "experiment": "sacral-displacement",
            "case": self.case,
            "subject": self.subject,
            "activation": self.activation,
            "peak_displacement_mm": self.peak_displacement * 1e3,
            "peak": joint_block(self.peaks, POTTED_JOINTS),
            **injury_block(self.subject, self.t12l1_peak),
            "energy_at_peak_J": float(self.energy_at_peak),
            "preload": {"T12L1_Fz_N": float(self.fz[0, J_T12L1]), "gravity": self.activation != "none"},
            "load_paths": load_path_block(self.rec, self.time, POTTED_JOINTS),
            "targets": _targets(self.case, self.peak_displacement) if self.activation == "none" else {},
        }


def _targets(case: str, d: float) -> dict:
    if case == "subfailure" and abs(d - C.POTTED_SUBFAILURE_D) < 1e-12:
        return {"T12L1_Fz_peak": C.TARGET_SUBFAILURE_PEAK, "t_Fz_ms": [10.0, 14.0]}
    if case == "failure" and abs(d - C.POTTED_FAILURE_D) < 1e-12:
        return {"T12L1_Fz_peak": C.TARGET_FAILURE_PEAK, "energy_at_peak_J": C.TARGET_FAILURE_ENERGY,
                "risk": C.TARGET_FAILURE_RISK}
    return {}


def sacral_displacement(case: str = "subfailure", peak_mm: float | None = None, subject: "str | int" = "M50",
                        activation: str = "none", dt: float | None = None,
                        duration: float = 0.040,
                        joints: JointParameters = JointParameters(),
                        failure_d: float = C.POTTED_FAILURE_D) -> ExperimentResult:
    """Run the potted-spine sacral-displacement experiment.

    ``case``: ``subfailure`` (D = 3 mm) or ``failure`` (the calibrated D); ``peak_mm`` sets D
    directly (mm, 0 < D <= 20). ``activation``: ``none`` is the study's osteoligamentous spine (no
    torso, muscles or IAP); any other state (relaxed, tensed, ...) adds the musculature and the IAP
    (Cox, chapter 5: predictions, not calibrations), preloaded at static equilibrium first.
    ``dt``: the internal step (default the model's).
    """
    if case not in CASES:
        raise InputError(f"unknown case {case!r}: accepted {', '.join(CASES)}")
    bare = isinstance(activation, str) and activation.strip().lower() == "none"
    if peak_mm is None:
        d = C.POTTED_SUBFAILURE_D if case == "subfailure" else failure_d
    else:
        d = checks.in_range("peak sacral displacement", peak_mm, 0.0, MAX_PEAK_MM, "mm",
                            low_open=True) * 1e-3
    duration = checks.in_range("duration", duration, *DURATION_RANGE, "s")
    subj = get_subject(subject)
    occ = Occupant(subj.name, "none" if bare else activation, muscles=not bare, iap=not bare)
    key = ("potted", subj.name, tuple(occ.targets()), occ.label, occ.muscles, joints, dt)
    sim = cached_simulation(key, lambda: potted_simulation(occ, dt, joints=joints, disk=True))
    t, ain = sacral_input(d, duration, sim.dt)
    rec = np.empty((t.size, NOUT))  # row 0: the state at rest
    rec[0] = sim.static_out
    status = sim.advance(ain, rec=rec[1:])
    if status:
        raise sim.range_error(status)
    return ExperimentResult(
        case=case, subject=subj.name, activation=occ.label, peak_displacement=d, time=t,
        displacement=rec[:, OUT_DRIVER_Z], fz=rec[:, OUT_FZ:OUT_FZ + NJ], fx=rec[:, OUT_FX:OUT_FX + NJ],
        my=rec[:, OUT_MY:OUT_MY + NJ], energy=rec[:, OUT_ENERGY], track=sim.track.copy(),
        status=status, rec=rec)
