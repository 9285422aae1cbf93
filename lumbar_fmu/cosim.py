"""Seat-occupant co-simulation in libcosim (Open Simulation Platform, via libcosimpy).

The seat FMU and LumbarSpine.fmu, coupled by the OSP system structure that ``lumbar-fmu build``
writes (``cosim/<seat>/OspSystemStructure.xml``): seat.az -> seat.az, seat.Fz -> occupant.Fz. The
floor pulse is fed to the seat's ``floor.az`` each communication step (a libcosim override
manipulator), sampled at the middle of the step. libcosim's fixed-step master steps both FMUs from
the same time and then exchanges the outputs (Jacobi), so each sees the other's values one
communication step late: the step must be short against the coupling's fastest mode (see README,
"Seats", for the step that meets the 2 % agreement with the monolithic solve).
"""
from __future__ import annotations

import math
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .layout import CONTRACT_JOINTS, OUT_SEAT_FZ
from .options import DEFAULT_ACTIVATION, Occupant
from .pulses import Pulse, parse_pulse
from .risk import faa_lumbar, risk_summary
from .simulate import TAIL
from .subjects import get_subject

#: communication step the README recommends (s); test_cosim checks the 2 % agreement at it
DEFAULT_STEP = 1e-4
ACTIVATION_CODES = {"none": 0, "relaxed": 1, "tensed": 2}

OCCUPANT_OUTPUTS = ([f"{j}.{k}" for j in CONTRACT_JOINTS for k in ("Fz", "Fx", "My")]
                    + ["T12L1.Fz_peak", "risk.T12L1", "DRIz", "lumbar_load_peak", "iap.p", "seat.Fz",
                       "torso.az", "pelvis.az"])
SEAT_OUTPUTS = ("seat.az", "seat.vz", "seat.z", "seat.force", "stroke_used", "energy_absorbed")


class CosimError(RuntimeError):
    """The co-simulation could not be set up or did not complete."""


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

    def _peak(self, name: str) -> float:
        h = self.occupant[name]
        return float(h[np.argmax(np.abs(h))])

    @property
    def peak(self) -> dict:
        out = {}
        for j in CONTRACT_JOINTS:
            fz = self.occupant[f"{j}.Fz"]
            i = int(np.argmax(fz))
            out[j] = {"Fz": float(fz[i]), "t_Fz": float(self.time[i]), "Fx": self._peak(f"{j}.Fx"),
                      "My": self._peak(f"{j}.My")}
        return out

    def to_json(self) -> dict:
        o, s = self.occupant, self.seat_out
        t12 = float(np.max(o["T12L1.Fz"]))
        lumbar = float(o["lumbar_load_peak"][-1])
        seat = {"name": self.seat, "pan_az_peak_mps2": float(np.max(np.abs(s["seat.az"])))}
        if self.seat != "rigid":
            seat.update({"stroke_used_m": float(np.max(s.get("stroke_used", np.zeros(1)))),
                         "energy_absorbed_J": float(np.max(s.get("energy_absorbed", np.zeros(1)))),
                         "max_compression_m": float(max(0.0, -np.min(s["seat.z"]))),
                         "peak_seat_force_N": float(np.max(s["seat.force"]))})
        return {
            "subject": self.subject,
            "activation": self.activation,
            "pulse": self.pulse.describe(),
            "duration_s": float(self.time[-1]),
            "peak": self.peak,
            "risk": risk_summary(o["risk.T12L1"][-1], t12),
            "DRIz": float(o["DRIz"][-1]),
            "lumbar_load_peak": lumbar,
            "faa_25_562_lumbar": faa_lumbar(lumbar),
            "seat_Fz_peak": float(np.max(o["seat.Fz"])),
            "torso_az_peak": float(np.max(np.abs(o["torso.az"]))),
            "pelvis_az_peak": float(np.max(np.abs(o["pelvis.az"]))),
            "iap": {"static_Pa": float(o["iap.p"][0]), "peak_Pa": float(np.max(o["iap.p"])),
                    "min_Pa": float(np.min(o["iap.p"]))},
            "seat": seat,
            "cosim": {"engine": self.engine, "step_s": self.step, "steps": int(len(self.time) - 1),
                      "wall_s": self.wall_s,
                      "realtime_factor": float(self.time[-1] / self.wall_s) if self.wall_s else None},
            **self.extra,
        }


def _fmu_dir(fmu_dir) -> Path:
    if fmu_dir is not None:
        d = Path(fmu_dir)
        if not (d / "LumbarSpine.fmu").is_file():
            raise CosimError(f"{d} holds no LumbarSpine.fmu: run `lumbar-fmu build --out {d}` first")
        return d
    from .fmu_build import build_all

    d = Path(tempfile.mkdtemp(prefix="lumbar_fmu_cosim_"))
    build_all(d)
    return d


def osp_with_step(osp: Path, step: float, folder: Path) -> Path:
    """A copy of the OSP system structure ``osp`` in ``folder`` with communication step ``step``
    (s) and absolute FMU paths."""
    from xml.etree import ElementTree as ET

    ns = "http://opensimulationplatform.com/MSMI/OSPSystemStructure"
    ET.register_namespace("", ns)
    tree = ET.parse(osp)
    root = tree.getroot()
    root.find(f"{{{ns}}}BaseStepSize").text = repr(float(step))
    for sim in root.iter(f"{{{ns}}}Simulator"):
        sim.set("stepSize", repr(float(step)))
        sim.set("source", str((osp.parent / sim.get("source")).resolve()))
    out = folder / "OspSystemStructure.xml"
    tree.write(out, encoding="utf-8", xml_declaration=True)
    return out


def static_seat_force(subject, activation) -> float:
    """The occupant's static force on the seat pan (N): the seat FMU's occupant_static_load."""
    from .core import Simulation

    occ = Occupant(get_subject(subject).name, activation)
    return float(Simulation(occ.model("seated")).static_out[OUT_SEAT_FZ])


def cosim(pulse="faa-25.562-b1", seat: str = "stroking", subject="M50",
          activation: str = DEFAULT_ACTIVATION, *, step: float = DEFAULT_STEP,
          duration: float | None = None, fmu_dir=None, seat_params: dict | None = None) -> CosimResult:
    """Run the seat FMU of ``seat`` and LumbarSpine.fmu in libcosim with ``pulse`` on the floor.

    ``fmu_dir``: a folder written by ``lumbar-fmu build`` (default: build into a temporary one).
    ``seat_params`` set the seat FMU's parameters (names and ranges of ``seats.parameters``)."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimObserver import CosimObserver

    from seats.parameters import check_kind, values

    kind = check_kind(seat)
    values(kind, **(seat_params or {}))  # reject bad seat parameters before anything runs
    if activation not in ACTIVATION_CODES:
        raise CosimError(f"activation {activation!r}: the FMU takes {', '.join(ACTIVATION_CODES)}")
    if not (math.isfinite(step) and 1e-6 <= step <= 0.01):
        raise CosimError(f"communication step {step!r} s outside the accepted range 1e-6 to 0.01 s")
    p = parse_pulse(pulse)
    subj = get_subject(subject)
    if duration is None:
        duration = p.duration + TAIL
    n = int(round(duration / step))
    d = _fmu_dir(fmu_dir)
    osp = d / "cosim" / kind / "OspSystemStructure.xml"
    if not osp.is_file():
        raise CosimError(f"{osp} is missing: run `lumbar-fmu build --out {d}`")

    log_output_level(CosimLogLevel.ERROR)
    with tempfile.TemporaryDirectory(prefix="lumbar_fmu_osp_") as tmp:
        ex = CosimExecution.from_osp_config_file(str(osp_with_step(osp, step, Path(tmp))))
    if ex is None:
        raise CosimError(f"libcosim could not load {osp}")
    ids = {s.name.decode(): s.index for s in ex.slave_infos()}
    i_seat, i_occ = ids["seat"], ids["occupant"]
    vr_seat = {v.name.decode(): v.reference for v in ex.slave_variables(i_seat)}
    vr_occ = {v.name.decode(): v.reference for v in ex.slave_variables(i_occ)}
    ex.integer_initial_value(i_occ, vr_occ["subject"], subj.code)
    ex.integer_initial_value(i_occ, vr_occ["activation"], ACTIVATION_CODES[activation])
    ex.boolean_initial_value(i_occ, vr_occ["muscles"], activation != "none")
    ex.real_initial_value(i_seat, vr_seat["occupant_static_load"], static_seat_force(subj.name, activation))
    for name, value in (seat_params or {}).items():
        ex.real_initial_value(i_seat, vr_seat[name], float(value))
    manip = CosimManipulator.create_override()
    ex.add_manipulator(manip)
    obs = CosimObserver.create_time_series(buffer_size=n + 2)
    ex.add_observer(obs)
    occ_names = OCCUPANT_OUTPUTS
    seat_names = [s for s in SEAT_OUTPUTS if s in vr_seat]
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
