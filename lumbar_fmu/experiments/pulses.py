"""Seat-pan (or floor) acceleration pulses: parametric, named standard pulses, and CSV files.

Accelerations are kinematic (0 at rest), upward positive, in m/s^2; ``ax`` is fore-aft, forward
positive. Before t = 0 and after the pulse ends a pulse is zero.

Specs accepted by ``parse_pulse``:

- ``halfsine:<g>g:<ms>ms``: a = A sin(pi t / T) for 0 <= t <= T;
- ``triangle:<g>g:<rise_ms>ms:<ms>ms``: linear rise to A at the rise time, linear fall to zero at T;
- ``slams:<g>g:<ms>ms:<n>x:<period>s``: a train of ``n`` identical half-sine slams, one every
  ``period`` seconds from t = 0 (a planing boat's repeated impacts), at most ``MAX_TRAIN_S`` long;
- a named standard pulse (``pulses.LIBRARY``; ``lumbar-fmu pulses`` lists them);
- a CSV file with a header ``time,az`` (optionally ``,ax``), in s and m/s^2 (``units="g"`` for g).
"""
from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import checks
from ..errors import PulseError
from ..parameters.constants import GRAVITY, MAX_DURATION, MAX_SEAT_ACCELERATION

#: longest parametric pulse accepted (ms)
MAX_PULSE_MS = 1e4
#: longest pulse train accepted (s): a run's longest (``constants.MAX_DURATION``)
MAX_TRAIN_S = MAX_DURATION
#: most slams a train holds
MAX_SLAMS = 10000

__all__ = ["DEFAULT_PULSE", "LIBRARY", "Pulse", "PulseError", "halfsine", "parse_pulse",
           "read_csv_pulse", "slam_train", "triangle"]

_FORMS = ("halfsine:<g>g:<ms>ms, triangle:<g>g:<rise_ms>ms:<ms>ms, slams:<g>g:<ms>ms:<n>x:<period>s, "
          "a named pulse (lumbar-fmu pulses), or a CSV file with a header time,az")


@dataclass(frozen=True)
class Pulse:
    """A pulse as piecewise-linear or analytic components.

    ``kind`` is ``halfsine``, ``breakpoints`` (piecewise-linear through ``points``), ``table`` or
    ``train`` (``repeat`` copies of the pulse ``base``, one every ``period`` seconds).
    ``points`` holds (t, az_over_peak) breakpoints; ``scale_z``/``scale_x`` project the shape on the
    vertical and fore-aft axes (m/s^2 per unit shape).
    """

    name: str
    kind: str
    duration: float
    peak: float = 0.0  # m/s^2, resultant peak of the shape
    scale_z: float = 1.0
    scale_x: float = 0.0
    points: tuple = ()
    table: tuple = ()  # (time, az, ax) arrays for CSV pulses
    source: str = ""
    description: str = ""
    tags: tuple = field(default_factory=tuple)
    base: "Pulse | None" = None
    repeat: int = 1
    period: float = 0.0

    def _local(self, t: "float | np.ndarray") -> np.ndarray:
        """A train's time within its current slam (s); before 0 or after the last slam, a time past
        the base pulse (where it is zero)."""
        t = np.asarray(t, dtype=float)
        k = np.floor(t / self.period)
        inside = (k >= 0) & (k < self.repeat)
        return np.where(inside, t - k * self.period, self.period + self.base.duration + 1.0)

    def shape(self, t: np.ndarray) -> np.ndarray:
        """The pulse's shape at times ``t`` (s), times its peak (m/s^2)."""
        t = np.asarray(t, dtype=float)
        if self.kind == "halfsine":
            s = np.sin(np.pi * np.clip(t, 0.0, self.duration) / self.duration)
            return np.where((t >= 0) & (t <= self.duration), s, 0.0) * self.peak
        tp = np.array([p[0] for p in self.points])
        ap = np.array([p[1] for p in self.points])
        return np.interp(t, tp, ap, left=0.0, right=0.0) * self.peak

    def az(self, t: float | np.ndarray) -> np.ndarray:
        """Vertical kinematic acceleration (m/s^2) at times ``t`` (s)."""
        if self.kind == "table":
            time, az, _ = self.table
            return np.interp(np.asarray(t, float), time, az, left=0.0, right=0.0)
        if self.kind == "train":
            return self.base.az(self._local(t))
        return self.shape(t) * self.scale_z

    def ax(self, t: float | np.ndarray) -> np.ndarray:
        """Fore-aft kinematic acceleration (m/s^2) at times ``t`` (s)."""
        if self.kind == "table":
            time, _, ax = self.table
            return np.interp(np.asarray(t, float), time, ax, left=0.0, right=0.0)
        if self.kind == "train":
            return self.base.ax(self._local(t))
        return self.shape(t) * self.scale_x

    @property
    def peak_az(self) -> float:
        """The vertical acceleration of largest magnitude (m/s^2), with its sign: negative for a
        pulse that pulls the seat down."""
        if self.kind == "train":
            return self.base.peak_az
        t = np.linspace(0.0, self.duration, 4001)
        a = self.az(t)
        return float(a[np.argmax(np.abs(a))])

    @property
    def delta_v(self) -> float:
        """Vertical velocity change (m/s)."""
        if self.kind == "train":
            return self.repeat * self.base.delta_v
        t = np.linspace(0.0, self.duration, 20001)
        return float(np.trapezoid(self.az(t), t))

    def describe(self) -> dict:
        """Name, duration, peak, velocity change, source and description (the JSON ``pulse``)."""
        return {"name": self.name, "duration_s": self.duration, "peak_az_g": self.peak_az / GRAVITY,
                "delta_v_mps": self.delta_v, "source": self.source, "description": self.description}


def halfsine(peak_g: float, duration_ms: float, name: str | None = None, **kw) -> Pulse:
    """A = peak_g g for a half-sine of ``duration_ms``."""
    _check_level(peak_g, duration_ms)
    return Pulse(name or f"halfsine:{peak_g:g}g:{duration_ms:g}ms", "halfsine", duration_ms / 1e3,
                 peak=peak_g * GRAVITY, **kw)


def triangle(peak_g: float, rise_ms: float, duration_ms: float, name: str | None = None,
             scale_z: float = 1.0, scale_x: float = 0.0, **kw) -> Pulse:
    """A triangle: linear rise to ``peak_g`` g at ``rise_ms``, linear fall to zero at ``duration_ms``."""
    _check_level(peak_g, duration_ms)
    if not (0.0 <= rise_ms <= duration_ms):
        raise PulseError(f"triangle rise time {rise_ms:g} ms must lie in 0 to the duration "
                         f"{duration_ms:g} ms")
    pts = ((0.0, 0.0), (rise_ms / 1e3, 1.0), (duration_ms / 1e3, 0.0))
    if rise_ms == 0.0:
        pts = ((0.0, 1.0), (duration_ms / 1e3, 0.0))
    return Pulse(name or f"triangle:{peak_g:g}g:{rise_ms:g}ms:{duration_ms:g}ms", "breakpoints",
                 duration_ms / 1e3, peak=peak_g * GRAVITY, points=pts, scale_z=scale_z,
                 scale_x=scale_x, **kw)


def slam_train(peak_g: float, duration_ms: float, n: float, period_s: float, name: str | None = None) -> Pulse:
    """``n`` half-sine slams of ``peak_g`` g and ``duration_ms``, one every ``period_s`` seconds from
    t = 0; the train may last at most ``MAX_TRAIN_S``."""
    base = halfsine(peak_g, duration_ms)
    if not (float(n).is_integer() and 1 <= n <= MAX_SLAMS):
        raise PulseError(f"a slam train holds a whole number of slams, 1 to {MAX_SLAMS}, got {n:g}")
    n = int(n)
    checks.in_range("slam period", period_s, base.duration, MAX_TRAIN_S, "s", error=PulseError)
    total = (n - 1) * period_s + base.duration
    if total > MAX_TRAIN_S:
        raise PulseError(f"{n} slams every {period_s:g} s last {total:g} s, beyond the accepted "
                         f"{MAX_TRAIN_S:g} s (a run's longest): fewer slams or a shorter period")
    return Pulse(name or f"slams:{peak_g:g}g:{duration_ms:g}ms:{n}x:{period_s:g}s", "train", total,
                 peak=base.peak, base=base, repeat=n, period=float(period_s),
                 source="a train of identical half-sine slams (planing-boat repeated impacts)",
                 description=f"{n} half-sine slams of {peak_g:g} g and {duration_ms:g} ms, "
                             f"one every {period_s:g} s")


def _check_level(peak_g: float, duration_ms: float) -> None:
    checks.in_range("pulse duration", duration_ms, 0.0, MAX_PULSE_MS, "ms", error=PulseError,
                    low_open=True)
    checks.acceleration("pulse peak", peak_g * GRAVITY, error=PulseError)


# ----------------------------------------------------------------------------------------------
# Named standard pulses (14 CFR 23/25/27/29.562). FAA pulses are ideal triangles: peak at the
# rise time, linear fall to zero, total duration T = 2 dv / peak so that the velocity change is the
# regulation's minimum. "-spine" variants project the test's combined vector on the spine axis: the
# first (vertical/combined) dynamic test of 14 CFR 23/25/27/29.562(b)(1) directs the impact 30 deg
# off the occupant's spine axis (airplanes pitched 60 deg nose up; rotorcraft 30 deg), so the seat
# sees cos 30 of the pulse along the spine and sin 30 fore-aft (rearward: ax < 0).
# ----------------------------------------------------------------------------------------------
FT = 0.3048
FAA_PITCH_DEG = 30.0


def _faa(name: str, peak_g: float, rise_s: float, dv_fps: float, cfr: str, note: str) -> list[Pulse]:
    duration = 2.0 * dv_fps * FT / (peak_g * GRAVITY)
    c, s = math.cos(math.radians(FAA_PITCH_DEG)), math.sin(math.radians(FAA_PITCH_DEG))
    src = f"14 CFR {cfr}: {note}"
    base = dict(source=src)
    return [
        triangle(peak_g, rise_s * 1e3, duration * 1e3, name=name,
                 description=f"pure vertical: {peak_g:g} g triangle, rise {rise_s * 1e3:g} ms, "
                             f"dv {dv_fps:g} ft/s, all of it along the spine", **base),
        triangle(peak_g, rise_s * 1e3, duration * 1e3, name=name + "-spine", scale_z=c, scale_x=-s,
                 description=f"projected on the spine axis for the {FAA_PITCH_DEG:g} deg test "
                             f"pitch: {peak_g * c:.1f} g along the spine, {peak_g * s:.1f} g rearward",
                 **base),
    ]


LIBRARY: dict[str, Pulse] = {}
for _p in (
    _faa("faa-25.562-b1", 14.0, 0.080, 35.0, "25.562(b)(1)",
         "transport airplanes, peak at least 14 g within 0.08 s, dv at least 35 ft/s")
    + _faa("faa-23.562-b1-19g", 19.0, 0.050, 31.0, "23.562(b)(1)",
           "normal-category airplanes, 19 g within 0.05 s, dv at least 31 ft/s")
    + _faa("faa-23.562-b1-15g", 15.0, 0.060, 31.0, "23.562(b)(1)",
           "normal-category airplanes, 15 g within 0.06 s, dv at least 31 ft/s")
    + _faa("faa-27.562-b1", 30.0, 0.031, 30.0, "27.562(b)(1)",
           "normal-category rotorcraft, 30 g within 0.031 s, dv at least 30 ft/s")
    + _faa("faa-29.562-b1", 30.0, 0.031, 30.0, "29.562(b)(1)",
           "transport-category rotorcraft, 30 g within 0.031 s, dv at least 30 ft/s")
):
    LIBRARY[_p.name] = _p
LIBRARY["ejection-catapult"] = Pulse(
    "ejection-catapult", "breakpoints", 0.135, peak=18.0 * GRAVITY,
    points=((0.0, 0.0), (0.035, 15.0 / 18.0), (0.125, 1.0), (0.135, 0.0)),
    source="historical ejection-seat catapult data (about 15 g rising to 18 g, held 0.1-0.14 s, "
           "60 ft/s exit velocity; e.g. Latham 1957, Proc R Soc B 147:121; MIL-S-9479)",
    description="rise to 15 g in 35 ms, 15 to 18 g by 125 ms, off by 135 ms: dv 18.0 m/s (59 ft/s)")
LIBRARY["boat-slam-10g-100ms"] = halfsine(
    10.0, 100.0, name="boat-slam-10g-100ms",
    source="planing-boat slam laboratory tests (half-sine, about 100 ms, up to 10-20 g)",
    description="half-sine 10 g, 100 ms")
LIBRARY["ubb-halfsine-15g-10ms"] = halfsine(
    15.0, 10.0, name="ubb-halfsine-15g-10ms",
    source="underbody-blast seat-pan pulses of the study's range (3-15 g single impacts)",
    description="half-sine 15 g, 10 ms")

DEFAULT_PULSE = "faa-25.562-b1"

_NUM = r"([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)"


def parse_pulse(spec: "str | Path | Pulse", units: str = "si") -> Pulse:
    """A ``Pulse`` from a spec string, a named pulse, or a CSV path (see the module docstring)."""
    if isinstance(spec, Pulse):
        return spec
    if units not in ("si", "g"):
        raise PulseError(f"unknown units {units!r}: accepted si (m/s2) or g")
    s = str(spec).strip()
    if not s:
        raise PulseError(f"no pulse given: accepted {_FORMS}")
    if s in LIBRARY:
        return LIBRARY[s]
    low = s.lower()
    if low.startswith("halfsine:"):
        m = re.fullmatch(rf"halfsine:{_NUM}g:{_NUM}ms", low)
        if not m:
            raise PulseError(f"cannot read {s!r}: the half-sine form is halfsine:<g>g:<ms>ms, "
                             "e.g. halfsine:10g:100ms")
        return halfsine(float(m.group(1)), float(m.group(2)))
    if low.startswith("triangle:"):
        m = re.fullmatch(rf"triangle:{_NUM}g:{_NUM}ms:{_NUM}ms", low)
        if not m:
            raise PulseError(f"cannot read {s!r}: the triangle form is "
                             "triangle:<g>g:<rise_ms>ms:<ms>ms, e.g. triangle:14g:80ms:155ms")
        return triangle(float(m.group(1)), float(m.group(2)), float(m.group(3)))
    if low.startswith("slams:"):
        m = re.fullmatch(rf"slams:{_NUM}g:{_NUM}ms:{_NUM}x:{_NUM}s", low)
        if not m:
            raise PulseError(f"cannot read {s!r}: the slam-train form is slams:<g>g:<ms>ms:<n>x:<period>s, "
                             "e.g. slams:20g:50ms:30x:2s")
        return slam_train(float(m.group(1)), float(m.group(2)), float(m.group(3)), float(m.group(4)))
    path = Path(s)
    if path.suffix.lower() == ".csv" or path.exists():
        return read_csv_pulse(path, units)
    raise PulseError(f"unknown pulse {s!r}: accepted {_FORMS}")


def read_csv_pulse(path: "str | Path", units: str = "si") -> Pulse:
    """A tabulated pulse from a CSV file with header ``time,az`` (and optional ``ax``)."""
    path = Path(path)
    if not path.is_file():
        raise PulseError(f"pulse file {path} does not exist")
    text = path.read_text(encoding="utf-8", errors="replace")
    # (file line number, text) of the lines that carry data: blank and # lines are skipped
    lines = [(n, ln) for n, ln in enumerate(text.splitlines(), start=1)
             if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise PulseError(f"pulse file {path} is empty: it needs a header time,az and at least two rows")
    header_line, header_text = lines[0]
    header = [h.strip().lower() for h in next(csv.reader([header_text]))]
    if header[:2] != ["time", "az"] or not set(header) <= {"time", "az", "ax"}:
        raise PulseError(f"pulse file {path}, line {header_line}: header is {','.join(header)!r}, expected "
                         "time,az (optionally time,az,ax)")
    rows, numbers = [], []
    for n, ln in lines[1:]:
        row = next(csv.reader([ln]))
        if len(row) != len(header):
            raise PulseError(f"pulse file {path}, line {n}: {len(row)} columns, expected {len(header)}")
        try:
            rows.append([float(x) for x in row])
        except ValueError:
            raise PulseError(f"pulse file {path}, line {n}: {row!r} is not numeric") from None
        numbers.append(n)
    if len(rows) < 2:
        raise PulseError(f"pulse file {path} has {len(rows)} data rows: at least two are needed")
    a = np.array(rows)
    if not np.all(np.isfinite(a)):
        bad = numbers[int(np.argwhere(~np.isfinite(a))[0][0])]
        raise PulseError(f"pulse file {path}, line {bad}: NaN or infinite value; all values must be finite")
    time = a[:, 0]
    if np.any(np.diff(time) <= 0.0):
        bad = numbers[int(np.argmax(np.diff(time) <= 0.0)) + 1]
        raise PulseError(f"pulse file {path}, line {bad}: time is not strictly increasing")
    if time[0] < 0.0:
        raise PulseError(f"pulse file {path}: time starts at {time[0]:g} s; it must start at 0 s or later")
    factor = GRAVITY if units == "g" else 1.0
    az = a[:, 1] * factor
    ax = a[:, 2] * factor if a.shape[1] > 2 else np.zeros_like(az)
    peak = float(np.max(np.abs(np.concatenate([az, ax]))))
    if peak > MAX_SEAT_ACCELERATION:
        hint = " (is the file in m/s2 rather than g?)" if units == "g" else ""
        raise PulseError(f"pulse file {path}: peak acceleration {peak:.4g} m/s2 is beyond the accepted "
                         f"{MAX_SEAT_ACCELERATION:.4g} m/s2 (500 g){hint}")
    return Pulse(path.name, "table", float(time[-1]), peak=peak, table=(time, az, ax),
                 source=str(path), description=f"CSV pulse, {len(time)} rows, units {units}")
