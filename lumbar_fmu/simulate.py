"""Python API: run the seated occupant on a seat-pan pulse.

>>> from lumbar_fmu import run
>>> r = run("faa-25.562-b1", subject="M50")
>>> r.peak["T12L1"]["Fz"], r.risk_t12l1, r.driz

The run integrates the same Numba core (``core.Simulation``) that the command line and the FMU use.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import constants as C
from .core import Simulation
from .layout import (
    CONTRACT_JOINTS, GROUPS, J_L5S1, J_T12L1, JOINT_NAMES, NJ, NOUT, OUT_EABS, OUT_FX, OUT_FZ,
    OUT_IAP, OUT_MUSCLE, OUT_MY, OUT_PAN_AZ, OUT_SEAT_S, OUT_STROKE, TR_BOTTOM, TR_SEAT_FEL,
    OUT_PELVIS_AZ, OUT_SEAT_FZ, OUT_TORSO_AZ, TR_DRI_XMAX, TR_MAX_COMPRESSION, TR_PEAK_FX,
    TR_PEAK_FZ, TR_PEAK_MY, TR_T_FZ,
)
from .options import DEFAULT_ACTIVATION, Occupant
from .pulses import Pulse, PulseError, parse_pulse
from .risk import driz_from_peak, faa_lumbar, risk_summary, t12l1_risk
from .subjects import get_subject

#: Time a run lasts beyond the pulse, so that late peaks are caught (fmu-interface.md).
TAIL = 0.150
#: Most rows a run records (longer runs record every k-th step; peaks are tracked every step).
MAX_ROWS = 40000


class InputError(ValueError):
    """Seat input that cannot be used: NaN/Inf, or beyond the accepted magnitude."""


def check_input(az: np.ndarray, ax: np.ndarray, where: str = "seat input") -> None:
    """Reject non-finite or absurd seat accelerations with a message naming the accepted range."""
    for name, a in (("az", az), ("ax", ax)):
        a = np.asarray(a, dtype=float)
        if not np.all(np.isfinite(a)):
            i = int(np.argmax(~np.isfinite(a)))
            raise InputError(f"{where}: {name} is NaN or infinite at sample {i}; accelerations must "
                             "be finite")
        peak = float(np.max(np.abs(a))) if a.size else 0.0
        if peak > C.MAX_SEAT_ACCELERATION:
            raise InputError(f"{where}: |{name}| reaches {peak:.4g} m/s2, beyond the accepted "
                             f"{C.MAX_SEAT_ACCELERATION:.4g} m/s2 (500 g)")


@dataclass
class RunResult:
    """Histories and peaks of one seated run. SI units: s, N, N m, m/s^2."""

    subject: str
    activation: str
    pulse: Pulse
    dt: float
    time: np.ndarray
    az: np.ndarray  # kinematic seat acceleration at the recorded times
    ax: np.ndarray
    rec: np.ndarray  # (n, NOUT) outputs, layout OUT_*
    track: np.ndarray
    static: np.ndarray  # outputs at rest
    status: int
    targets: np.ndarray = field(default_factory=lambda: np.zeros(11))
    switches: tuple = (False, False)
    seat: str = "rigid"
    extra: dict = field(default_factory=dict)

    def muscle(self, group: str) -> np.ndarray:
        """History of the tension (N, both sides) of muscle group ``group`` (e.g. LUMULT)."""
        return self.rec[:, OUT_MUSCLE + GROUPS.index(group)]

    @property
    def iap(self) -> np.ndarray:
        """History of the intra-abdominal pressure (Pa)."""
        return self.rec[:, OUT_IAP]

    def joint(self, name: str, load: str = "Fz") -> np.ndarray:
        """History of ``load`` (Fz, Fx or My) at joint ``name`` (e.g. T12L1)."""
        j = JOINT_NAMES.index(name)
        col = {"Fz": OUT_FZ, "Fx": OUT_FX, "My": OUT_MY}[load]
        return self.rec[:, col + j]

    @property
    def peak(self) -> dict:
        tr = self.track
        out = {}
        for name in CONTRACT_JOINTS:
            j = JOINT_NAMES.index(name)
            out[name] = {"Fz": float(tr[TR_PEAK_FZ + j]), "t_Fz": float(tr[TR_T_FZ + j]),
                         "Fx": float(tr[TR_PEAK_FX + j]), "My": float(tr[TR_PEAK_MY + j])}
        return out

    @property
    def t12l1_peak(self) -> float:
        return float(self.track[TR_PEAK_FZ + J_T12L1])

    @property
    def risk_t12l1(self) -> float:
        return float(t12l1_risk(self.t12l1_peak, self.subject))

    @property
    def driz(self) -> float:
        return driz_from_peak(float(self.track[TR_DRI_XMAX]))

    @property
    def lumbar_load_peak(self) -> float:
        return float(self.track[TR_PEAK_FZ + J_L5S1])

    @property
    def max_compression(self) -> np.ndarray:
        return self.track[TR_MAX_COMPRESSION:TR_MAX_COMPRESSION + NJ].copy()

    def to_json(self) -> dict:
        static = {n: {"Fz": float(self.static[OUT_FZ + JOINT_NAMES.index(n)]),
                      "Fx": float(self.static[OUT_FX + JOINT_NAMES.index(n)]),
                      "My": float(self.static[OUT_MY + JOINT_NAMES.index(n)])} for n in CONTRACT_JOINTS}
        return {
            "subject": self.subject,
            "activation": self.activation,
            "pulse": self.pulse.describe(),
            "duration_s": float(self.time[-1]),
            "dt_s": self.dt,
            "peak": self.peak,
            "static": static,
            "risk": risk_summary(self.risk_t12l1, self.t12l1_peak),
            "DRIz": self.driz,
            "DRIz_limits": {"5pct_risk": C.DRI_5PCT, "AEP-55": C.DRI_AEP55_LIMIT},
            "lumbar_load_peak": self.lumbar_load_peak,
            "faa_25_562_lumbar": faa_lumbar(self.lumbar_load_peak),
            "seat_Fz_peak": float(np.max(self.rec[:, OUT_SEAT_FZ])),
            "torso_az_peak": float(np.max(np.abs(self.rec[:, OUT_TORSO_AZ]))),
            "pelvis_az_peak": float(np.max(np.abs(self.rec[:, OUT_PELVIS_AZ]))),
            "max_joint_compression_mm": {n: float(self.max_compression[JOINT_NAMES.index(n)] * 1e3)
                                         for n in CONTRACT_JOINTS},
            "muscles": {g: {"static_N": float(self.static[OUT_MUSCLE + i]),
                            "peak_N": float(np.max(self.rec[:, OUT_MUSCLE + i])),
                            "activation": float(self.targets[i])} for i, g in enumerate(GROUPS)},
            "iap": {"static_Pa": float(self.static[OUT_IAP]), "peak_Pa": float(np.max(self.iap)),
                    "min_Pa": float(np.min(self.iap))},
            "switches": {"muscles": self.switches[0], "iap": self.switches[1]},
            "seat": self.seat_summary(),
            "warnings": self.warnings(),
            **self.extra,
        }

    def seat_summary(self) -> dict:
        """The seat's response: stroke used, energy absorbed, peak element force, bottoming."""
        r = self.rec
        out = {"name": self.seat, "pan_az_peak_mps2": float(np.max(np.abs(r[:, OUT_PAN_AZ])))}
        if self.seat != "rigid":
            out.update({"stroke_used_m": float(np.max(r[:, OUT_STROKE])),
                        "energy_absorbed_J": float(np.max(r[:, OUT_EABS])),
                        "max_compression_m": float(max(0.0, -np.min(r[:, OUT_SEAT_S]))),
                        "peak_seat_force_N": float(self.track[TR_SEAT_FEL]),
                        "bottomed": bool(self.track[TR_BOTTOM] > 0.5)})
        return out

    def warnings(self) -> list[str]:
        w = []
        for n in CONTRACT_JOINTS:
            c = self.max_compression[JOINT_NAMES.index(n)]
            if c > C.MAX_JOINT_COMPRESSION:
                w.append(f"{n} compressed {c * 1e3:.1f} mm, beyond the joint law's valid range "
                         f"({C.MAX_JOINT_COMPRESSION * 1e3:.0f} mm): results past that are extrapolated")
        if self.status:
            w.append(f"the integration stopped being finite at step {self.status}")
        if self.seat != "rigid" and self.track[TR_BOTTOM] > 0.5:
            w.append(f"the {self.seat} seat bottomed out or reached an end stop")
        return w

    def plot(self, path) -> None:
        from .plotting import plot_run

        plot_run(self, path)


def run(pulse: "str | Pulse" = "faa-25.562-b1", subject="M50", activation=DEFAULT_ACTIVATION, *,
        muscles: bool = True, iap: bool = True, seat: str = "rigid", seat_params: dict | None = None,
        duration: float | None = None, dt: float | None = None, units: str = "si",
        accelerometer_input: bool = False, gravity: float = C.GRAVITY) -> RunResult:
    """Run the seated occupant with ``pulse`` as the seat-pan acceleration, or, with a ``seat``
    other than rigid (cushion, stroking, suspension; ``seat_params`` override its parameters), as
    the floor acceleration under that seat: seat and occupant then exchange force and motion inside
    one integrator (the monolithic coupled solve).

    ``activation``: none, relaxed, tensed, relaxed-study, tensed-study, or 11 values in 0-1 (see
    ``options.py``); ``muscles`` and ``iap`` switch the musculature and the intra-abdominal pressure.
    ``duration`` (s) defaults to the pulse plus 150 ms. ``dt`` is the internal step (default: the
    model's, ``constants.DEFAULT_DT``). With ``accelerometer_input`` the pulse includes gravity
    (+1 g at rest) and is converted to kinematic acceleration.
    """
    p = parse_pulse(pulse, units)
    subj = get_subject(subject)
    occ = Occupant(subj.name, activation, muscles, iap)
    model = occ.model("seated", gravity=gravity, accelerometer_input=accelerometer_input, seat=seat,
                      seat_params=seat_params)
    if duration is None:
        duration = p.duration + TAIL
    if not (np.isfinite(duration) and 0.0 < duration <= 60.0):
        raise ValueError(f"duration {duration!r} s outside the accepted range 0 < duration <= 60 s")
    sim = Simulation(model, dt)
    n = max(1, int(np.ceil(duration / sim.dt - 1e-9)))
    t = np.arange(n + 1) * sim.dt
    ain = np.zeros((n + 1, 2))
    ain[:, 0] = sim.kinematic(p.az(t))
    ain[:, 1] = p.ax(t)
    check_input(ain[:, 0], ain[:, 1], f"pulse {p.name}")
    stride = max(1, int(np.ceil(n / MAX_ROWS)))
    rec = np.zeros((n // stride, NOUT))
    status = sim.advance(ain, rec=rec, rec_stride=stride)
    rows = np.vstack([sim.static_out, rec])
    idx = np.concatenate([[0], np.arange(1, rec.shape[0] + 1) * stride])
    return RunResult(subj.name, occ.label, p, sim.dt, t[idx], ain[idx, 0], ain[idx, 1], rows,
                     sim.track.copy(), sim.static_out.copy(), status, model.targets, (muscles, iap),
                     seat=model.seat_kind)


__all__ = ["run", "RunResult", "InputError", "PulseError", "check_input"]
