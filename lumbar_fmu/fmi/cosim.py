"""Seat-occupant co-simulation in libcosim (Open Simulation Platform, via libcosimpy).

The seat FMU and LumbarSpine.fmu, coupled as ``structure.seat_occupant`` describes: seat.az ->
seat.az, seat.Fz -> occupant.Fz. The floor pulse is fed to the seat's ``floor.az`` each
communication step (a libcosim override manipulator), sampled at the middle of the step.
libcosim's fixed-step master steps both FMUs from the same time and then exchanges the outputs
(Jacobi), so each sees the other's values one communication step late: the step must be short
against the coupling's fastest mode (see README, "Seats", for the step that meets the 2 %
agreement with the monolithic solve). Needs the ``cosim`` extra (libcosimpy).
"""
from __future__ import annotations

import math
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from seats.parameters import SeatError, check_kind, values

from ..analysis.summary import header_block, history_peaks, injury_block, joint_block, seat_block
from ..errors import CosimError, InputError, require, seat_error
from ..experiments.pulses import Pulse, parse_pulse
from ..kernels.layout import OUT_SEAT_FZ
from ..model.assembly import design_occupant_mass
from ..model.occupant import DEFAULT_ACTIVATION, Occupant
from ..parameters.activation_states import ACTIVATION_CODES
from ..parameters.anatomy import JOINT_NAMES
from ..parameters.constants import RUN_TAIL
from ..parameters.subjects import get_subject
from ..solve.simulation import Simulation
from .structure import COSIM_STEP, MAX_COSIM_STEP, seat_occupant
from .variables import MODEL_IDENTIFIERS, lumbar_spine_variables, output_names, seat_variables

__all__ = ["COSIM_STEP", "CosimError", "CosimResult", "cosim", "static_seat_force"]

#: the states the FMU's activation parameter names (the custom state needs act.* values)
_CODES = {name: code for code, name in ACTIVATION_CODES.items() if name != "custom"}
#: accepted communication step (s)
STEP_RANGE = (1e-6, 0.01)


@dataclass
class CosimResult:
    """Histories of a co-simulation at its communication points (t = 0 is the static state)."""

    subject: str
    activation: str
    seat: str
    pulse: Pulse
    step: float
    time: np.ndarray
    floor_az: np.ndarray
    occupant: dict  # name -> history
    seat_out: dict  # name -> history
    wall_s: float
    engine: str = "libcosim"
    extra: dict = field(default_factory=dict)

    def _joint_histories(self, load: str) -> np.ndarray:
        return np.column_stack([self.occupant[f"{j}.{load}"] for j in JOINT_NAMES])

    @property
    def peak(self) -> dict:
        """Per joint the peaks at the communication points (N, N m, s)."""
        return joint_block(history_peaks(self.time, *(self._joint_histories(k) for k in ("Fz", "Fx", "My"))))

    def to_json(self) -> dict:
        """The co-simulation's JSON form: the keys of ``run``'s where they apply, and ``cosim``."""
        o, s = self.occupant, self.seat_out
        return {
            **header_block(self.subject, self.activation, self.pulse, self.time[-1]),
            "peak": self.peak,
            **injury_block(self.subject, float(o["T12L1.Fz_peak"][-1]), float(o["lumbar_load_peak"][-1]),
                           float(o["DRIz"][-1])),
            "seat_Fz_peak": float(np.max(o["seat.Fz"])),
            "torso_az_peak": float(np.max(np.abs(o["torso.az"]))),
            "pelvis_az_peak": float(np.max(np.abs(o["pelvis.az"]))),
            "iap": {"static_Pa": float(o["iap.p"][0]), "peak_Pa": float(np.max(o["iap.p"])),
                    "min_Pa": float(np.min(o["iap.p"]))},
            "seat": seat_block(self.seat, s["seat.az"], s["seat.z"], s.get("stroke_used"),
                               s.get("energy_absorbed"), float(np.max(s["seat.force"]))),
            "cosim": {"engine": self.engine, "seat_fmu": f"{MODEL_IDENTIFIERS[self.seat]}.fmu",
                      "step_s": self.step, "steps": int(len(self.time) - 1), "wall_s": self.wall_s,
                      "realtime_factor": float(self.time[-1] / self.wall_s) if self.wall_s else None},
            **self.extra,
        }


def _fmu_dir(fmu_dir: "str | Path | None") -> Path:
    if fmu_dir is not None:
        d = Path(fmu_dir)
        if not (d / "LumbarSpine.fmu").is_file():
            raise CosimError(f"{d} holds no LumbarSpine.fmu: run `lumbar-fmu build --out {d}` first")
        return d
    from .build import build_all

    d = Path(tempfile.mkdtemp(prefix="lumbar_fmu_cosim_"))
    build_all(d)
    return d


def static_seat_force(subject: "str | int", activation: object) -> float:
    """The occupant's static force on the seat pan (N): the seat FMU's occupant_static_load."""
    occ = Occupant(get_subject(subject).name, activation)
    return float(Simulation(occ.model("seated")).static_out[OUT_SEAT_FZ])


def cosim(pulse: "str | Pulse" = "faa-25.562-b1", seat: str = "stroking", subject: "str | int" = "M50",
          activation: str = DEFAULT_ACTIVATION, *, step: float = COSIM_STEP,
          duration: float | None = None, fmu_dir: "str | Path | None" = None,
          seat_params: dict | None = None, extrapolate: bool = True,
          check_step: bool = True) -> CosimResult:
    """Run the seat FMU of ``seat`` and LumbarSpine.fmu in libcosim with ``pulse`` on the floor.

    ``fmu_dir``: a folder written by ``lumbar-fmu build`` (default: build into a temporary one).
    ``seat_params`` set the seat FMU's parameters (names and ranges of ``seats.parameters``);
    ``extrapolate``: the seat FMU's ``extrapolate_occupant_force`` (ramp the occupant force over
    each step at the rate of its last two values, against the lag of explicit coupling). A step
    beyond the seat's measured limit of stability and accuracy (``structure.MAX_COSIM_STEP``) is
    refused unless ``check_step`` is off."""
    require("libcosimpy", "cosim")
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver

    try:
        kind = check_kind(seat)
        values(kind, design_occupant_mass(), **(seat_params or {}))  # reject bad seat parameters first
    except SeatError as exc:
        raise seat_error(exc) from None
    if activation not in _CODES:
        raise InputError(f"activation {activation!r}: the FMU takes {', '.join(_CODES)}")
    if not (math.isfinite(step) and STEP_RANGE[0] <= step <= STEP_RANGE[1]):
        raise CosimError(f"communication step {step!r} s outside the accepted range "
                         f"{STEP_RANGE[0]:g} to {STEP_RANGE[1]:g} s")
    if check_step and step > MAX_COSIM_STEP[kind] * (1 + 1e-9):
        raise CosimError(f"communication step {step:g} s is beyond the {MAX_COSIM_STEP[kind]:g} s at which the "
                         f"{kind} seat's explicit coupling stays stable and within 1 % of the monolithic "
                         f"solve (measured: tools/cosim_step_limits.py); use --step {MAX_COSIM_STEP[kind]:g} or less "
                         f"(recommended {COSIM_STEP:g})")
    p = parse_pulse(pulse)
    subj = get_subject(subject)
    if duration is None:
        duration = p.duration + RUN_TAIL
    n = int(round(duration / step))
    system = seat_occupant(kind, _fmu_dir(fmu_dir), step)
    for path in system.components.values():
        if not Path(path).is_file():
            raise CosimError(f"{path} is missing: run `lumbar-fmu build --out {Path(path).parent}`")

    log_output_level(CosimLogLevel.ERROR)
    with tempfile.TemporaryDirectory(prefix="lumbar_fmu_osp_") as tmp:
        ex = CosimExecution.from_osp_config_file(str(system.write_osp(Path(tmp) / "OspSystemStructure.xml",
                                                                      relative=False)))
    if ex is None:
        raise CosimError(f"libcosim could not load the {kind} seat + occupant system")
    ids = {s.name.decode(): s.index for s in ex.slave_infos()}
    i_seat, i_occ = ids["seat"], ids["occupant"]
    vr_seat = {v.name.decode(): v.reference for v in ex.slave_variables(i_seat)}
    vr_occ = {v.name.decode(): v.reference for v in ex.slave_variables(i_occ)}
    ex.integer_initial_value(i_occ, vr_occ["subject"], subj.code)
    ex.integer_initial_value(i_occ, vr_occ["activation"], _CODES[activation])
    ex.boolean_initial_value(i_occ, vr_occ["muscles"], activation != "none")
    ex.real_initial_value(i_seat, vr_seat["occupant_static_load"], static_seat_force(subj.name, activation))
    for name, value in (seat_params or {}).items():
        ex.real_initial_value(i_seat, vr_seat[name], float(value))
    ex.boolean_initial_value(i_seat, vr_seat["extrapolate_occupant_force"], bool(extrapolate))
    manip = CosimManipulator.create_override()
    ex.add_manipulator(manip)
    obs = CosimObserver.create_time_series(buffer_size=n + 2)
    ex.add_observer(obs)
    occ_names = output_names(lumbar_spine_variables(), real_only=True)
    seat_names = output_names(seat_variables(kind), real_only=True)
    series = [(i_occ, vr_occ[k]) for k in occ_names] + [(i_seat, vr_seat[k]) for k in seat_names]
    for idx, vr in series:
        obs.start_time_series(idx, vr, CosimVariableType.REAL)
    t = np.arange(n + 1) * step
    floor = p.az(t[:-1] + 0.5 * step)
    vr_floor = [vr_seat["floor.az"]]
    # libcosim steps the two FMUs on worker threads; both embed this Python, so they take turns on
    # its GIL: a short switch interval hands it over promptly (about 1.5x faster here)
    switch = sys.getswitchinterval()
    sys.setswitchinterval(1e-5)
    t0 = time.perf_counter()
    try:
        for k in range(n):
            manip.slave_real_values(i_seat, vr_floor, [float(floor[k])])
            if not ex.step():
                raise CosimError(f"libcosim step {k + 1} (t = {t[k]:.6g} s) failed: an FMU reported "
                                 "an error (see its log)")
    finally:
        sys.setswitchinterval(switch)
    wall = time.perf_counter() - t0
    hist = np.zeros((n + 1, len(series)))
    for c, (idx, vr) in enumerate(series):
        _, steps, h = obs.time_series_real_samples(idx, vr, 1, n)
        if len(h) != n or list(steps[:1]) != [1]:
            raise CosimError(f"libcosim recorded {len(h)} of {n} samples")
        hist[1:, c] = h
    hist[0] = hist[1]  # t = 0: the first sample after one step stands for the static state
    occ_h, seat_h = hist[:, :len(occ_names)], hist[:, len(occ_names):]
    return CosimResult(subj.name, activation, kind, p, step, t, np.concatenate([[0.0], floor]),
                       {k: occ_h[:, i] for i, k in enumerate(occ_names)},
                       {k: seat_h[:, i] for i, k in enumerate(seat_names)}, wall)
