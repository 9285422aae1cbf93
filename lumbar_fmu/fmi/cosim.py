"""Seat-occupant co-simulation in libcosim (Open Simulation Platform, via libcosimpy).

The seat FMU and LumbarSpine.fmu, coupled as ``structure.seat_occupant`` describes: seat.az ->
seat.az, seat.Fz -> occupant.Fz. Three ways in, one runner (``_execute``): ``cosim`` (our seat
FMUs, loaded as an OSP system structure), ``cosim_ssp`` (any SSP package holding LumbarSpine and a
seat: ours or a user's) and ``cosim_seat_fmu`` (a user's seat FMU, its ports mapped and checked by
``byo_seat``, written as an SSP and run as one). The floor pulse is fed to the seat's floor input
each communication step (a libcosim override manipulator), sampled at the middle of the step.
libcosim's fixed-step master steps both FMUs from the same time and then exchanges the outputs
(Jacobi), so each sees the other's values one communication step late: the step must be short
against the coupling's fastest mode (see docs/seats.md, "Co-simulation step", for the step that meets the 2 %
agreement with the monolithic solve). Needs the ``cosim`` extra (libcosimpy).
"""
from __future__ import annotations

import math
import sys
import tempfile
import time
from dataclasses import dataclass, field, replace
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
from .system_roles import check_bindings, floor_input, roles, seat_kind
from .variables import MODEL_IDENTIFIERS, lumbar_spine_variables, output_names, seat_variables

__all__ = ["COSIM_STEP", "CosimError", "CosimResult", "cosim", "cosim_seat_fmu", "cosim_ssp", "static_seat_force",
           "system_parameters"]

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
    #: how the system was loaded (``osp``, ``ssp``) and the seat FMU's file name
    system: str = "osp"
    seat_fmu: str = ""
    ssp: str | None = None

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
            "seat": seat_block(self.seat, s["seat.az"], s.get("seat.z"), s.get("stroke_used"),
                               s.get("energy_absorbed"),
                               float(np.max(s["seat.force"])) if "seat.force" in s else None),
            "cosim": {"engine": self.engine, "system": self.system, "ssp": self.ssp,
                      "seat_fmu": self.seat_fmu or f"{MODEL_IDENTIFIERS[self.seat]}.fmu",
                      "step_s": self.step, "steps": int(len(self.time) - 1), "wall_s": self.wall_s,
                      "realtime_factor": float(self.time[-1] / self.wall_s) if self.wall_s else None},
            **self.extra,
        }

    def plot(self, path: "str | Path") -> Path:
        """Joint-force histories, floor and pan acceleration, and the T12/L1 risk curve."""
        from ..analysis.plotting import plot_cosim

        return plot_cosim(self, path)


def _fmu_dir(fmu_dir: "str | Path | None", kind: str | None = None, progress=None) -> Path:
    """``fmu_dir``, checked; or a temporary folder with what the run needs built into it
    (LumbarSpine.fmu and the seat FMU of ``kind``; ``progress(message)`` is told of each step)."""
    if fmu_dir is not None:
        d = Path(fmu_dir)
        if not (d / "LumbarSpine.fmu").is_file():
            raise CosimError(f"{d} holds no LumbarSpine.fmu: run `lumbar-fmu build --out {d}` first")
        return d
    from .build import build_lumbar_spine, build_seat

    d = Path(tempfile.mkdtemp(prefix="lumbar_fmu_cosim_"))
    build_lumbar_spine(d, progress=progress)
    if kind is not None:
        build_seat(kind, d, progress=progress)
    return d


def static_seat_force(subject: "str | int", activation: object) -> float:
    """The occupant's static force on the seat pan (N): the seat FMU's occupant_static_load."""
    occ = Occupant(get_subject(subject).name, activation)
    return float(Simulation(occ.model("seated")).static_out[OUT_SEAT_FZ])


def occupant_parameters(subject: "str | int", activation: str) -> dict[str, object]:
    """LumbarSpine's parameters for ``subject`` and ``activation`` (a state the FMU names)."""
    if activation not in _CODES:
        raise InputError(f"activation {activation!r}: the FMU takes {', '.join(_CODES)}")
    return {"subject": get_subject(subject).code, "activation": _CODES[activation], "muscles": activation != "none"}


def system_parameters(kind: str, subject: "str | int" = "M50", activation: str = DEFAULT_ACTIVATION,
                      seat_params: dict | None = None, extrapolate: bool = True) -> dict[str, dict[str, object]]:
    """The parameters of our seat + occupant system, per component: the occupant's subject and
    activation; the seat's parameters (defaults, then ``seat_params``), the occupant's static load
    on it (so that it starts at rest) and its force extrapolation. ``cosim`` sets them as initial
    values; ``lumbar-fmu build`` binds them in the SSP packages' parameter sets."""
    try:
        kind = check_kind(kind)
        seat = values(kind, design_occupant_mass(), **(seat_params or {}))  # rejects bad seat parameters
    except SeatError as exc:
        raise seat_error(exc) from None
    names = {v.name for v in seat_variables(kind) if v.causality == "parameter"}
    seat = {k: float(v) for k, v in seat.items() if k in names}
    seat.update({"occupant_static_load": static_seat_force(subject, activation),
                 "extrapolate_occupant_force": bool(extrapolate)})
    return {"occupant": occupant_parameters(subject, activation), "seat": seat}


def _check_step(step: float) -> None:
    if not (math.isfinite(step) and STEP_RANGE[0] <= step <= STEP_RANGE[1]):
        raise CosimError(f"communication step {step!r} s outside the accepted range "
                         f"{STEP_RANGE[0]:g} to {STEP_RANGE[1]:g} s")


def _check_seat_step(kind: str, step: float) -> None:
    if step > MAX_COSIM_STEP[kind] * (1 + 1e-9):
        raise CosimError(f"communication step {step:g} s is beyond the {MAX_COSIM_STEP[kind]:g} s at which the "
                         f"{kind} seat's explicit coupling stays stable and within 1 % of the monolithic "
                         f"solve (measured: tools/cosim_step_limits.py); use --step {MAX_COSIM_STEP[kind]:g} or less "
                         f"(recommended {COSIM_STEP:g})")


def cosim(pulse: "str | Pulse" = "faa-25.562-b1", seat: str = "stroking", subject: "str | int" = "M50",
          activation: str = DEFAULT_ACTIVATION, *, step: float = COSIM_STEP,
          duration: float | None = None, fmu_dir: "str | Path | None" = None,
          seat_params: dict | None = None, extrapolate: bool = True,
          check_step: bool = True, progress=None) -> CosimResult:
    """Run the seat FMU of ``seat`` and LumbarSpine.fmu in libcosim with ``pulse`` on the floor.

    ``fmu_dir``: a folder written by ``lumbar-fmu build`` (default: build into a temporary one).
    ``seat_params`` set the seat FMU's parameters (names and ranges of ``seats.parameters``);
    ``extrapolate``: the seat FMU's ``extrapolate_occupant_force`` (ramp the occupant force over
    each step at the rate of its last two values, against the lag of explicit coupling). A step
    beyond the seat's measured limit of stability and accuracy (``structure.MAX_COSIM_STEP``) is
    refused unless ``check_step`` is off. ``progress(message)`` hears of the FMUs' build when
    there is no ``fmu_dir``."""
    require("libcosimpy", "cosim")
    from libcosimpy.CosimExecution import CosimExecution

    params = system_parameters(seat, subject, activation, seat_params, extrapolate)
    kind = check_kind(seat)
    _check_step(step)
    if check_step:
        _check_seat_step(kind, step)
    p = parse_pulse(pulse)
    system = seat_occupant(kind, _fmu_dir(fmu_dir, kind, progress), step, parameters=params)
    for path in system.components.values():
        if not Path(path).is_file():
            raise CosimError(f"{path} is missing: run `lumbar-fmu build --out {Path(path).parent}`")
    _quiet()
    with tempfile.TemporaryDirectory(prefix="lumbar_fmu_osp_") as tmp:
        ex = CosimExecution.from_osp_config_file(str(system.write_osp(Path(tmp) / "OspSystemStructure.xml",
                                                                      relative=False)))
    if ex is None:
        raise CosimError(f"libcosim could not load the {kind} seat + occupant system")
    return _execute(ex, system, p, step, duration, params, kind, "osp")


def _quiet() -> None:
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.ERROR)


def cosim_ssp(ssp: "str | Path", pulse: "str | Pulse" = "faa-25.562-b1", *, step: float | None = None,
              duration: float | None = None, subject: "str | int | None" = None,
              activation: str | None = None, floor: str | None = None, check_step: bool = True) -> CosimResult:
    """Run the SSP package ``ssp`` (ours from ``lumbar-fmu build``, or a user's) in libcosim with
    ``pulse`` on the floor: libcosim loads the SSD and applies its parameter sets; ``subject`` and
    ``activation`` override the occupant's (and our seat's static load) when given. The floor input
    is ``floor`` (ELEMENT.CONNECTOR, taken in m/s2) when given, else the component input that the
    system's connector floor.az feeds, else (a package written before the connectors) the one our
    annotation names, else an unconnected input named floor.az. ``step``: the communication step
    (default the SSP's OSP fixed step, else ``COSIM_STEP``)."""
    require("libcosimpy", "cosim")
    from libcosimpy.CosimExecution import CosimExecution

    from .ssp import libcosim_folder, read_ssp

    with tempfile.TemporaryDirectory(prefix="lumbar_fmu_ssp_") as tmp:
        system = read_ssp(ssp, Path(tmp) / "package")
        occ, seat, seat_ports = roles(system)
        kind = seat_kind(system, seat)
        step = system.step if step is None else float(step)
        _check_step(step)
        if check_step and kind in MAX_COSIM_STEP:
            _check_seat_step(kind, step)
        check_bindings(system)
        p = parse_pulse(pulse)
        fl = floor_input(system, seat, floor)
        system = replace(system, step=step, floor=fl)
        # libcosim applies the SSP's parameter sets itself; only what the caller overrides is set here
        bound = system.parameters.get(occ, {})
        initial = {occ: {}, seat: {}}
        if subject is not None or activation is not None:
            subj = subject if subject is not None else _subject_name(bound.get("subject", 1))
            act = activation if activation is not None else _activation_name(bound.get("activation", 1))
            initial[occ].update(occupant_parameters(subj, act))
            if kind in MODEL_IDENTIFIERS:
                initial[seat]["occupant_static_load"] = static_seat_force(subj, act)
        _quiet()
        ex = None
        try:
            # libcosim 0.10 refuses connections to the system's own connectors: it loads the
            # package with those left out, and the floor is fed through a manipulator
            ex = CosimExecution.from_ssp_file(str(libcosim_folder(ssp, Path(tmp) / "libcosim")),
                                              step_size=int(round(step * 1e9)))
        except AssertionError:
            pass
        if ex is None:
            raise CosimError(f"libcosim could not load {ssp} (run it with the libcosim log on to see why)")
        return _execute(ex, system, p, step, duration, initial, kind, "ssp", occ, seat, ssp=str(ssp),
                        ports=seat_ports)


def _subject_name(code: int) -> str:
    return get_subject(int(code)).name


def _activation_name(code: int) -> str:
    names = {c: n for n, c in _CODES.items()}
    if int(code) not in names:
        raise CosimError(f"the SSP sets the occupant's activation to {code}: this runner takes "
                         f"{', '.join(f'{c} ({n})' for n, c in _CODES.items())}")
    return names[int(code)]


def _set_initial(ex, index: int, refs: dict, values: dict, component: str) -> None:
    from libcosimpy.CosimEnums import CosimVariableType

    for name, value in values.items():
        if name not in refs:
            raise CosimError(f"{component} has no variable {name!r} to set")
        ref, typ = refs[name][0], CosimVariableType(refs[name][1])
        if typ == CosimVariableType.REAL:
            ex.real_initial_value(index, ref, float(value))
        elif typ == CosimVariableType.INTEGER:
            ex.integer_initial_value(index, ref, int(value))
        elif typ == CosimVariableType.BOOLEAN:
            ex.boolean_initial_value(index, ref, bool(value))
        else:
            raise CosimError(f"{component}.{name}: only Real, Integer and Boolean values can be set")


def _execute(ex, system, p: Pulse, step: float, duration: float | None, initial: dict, kind: str,
             loaded: str, occ: str = "occupant", seat: str = "seat", ssp: str | None = None,
             ports: dict[str, tuple[str, float, float]] | None = None) -> CosimResult:
    """Run a loaded libcosim execution of ``system``: the initial values ``initial`` (component ->
    name -> value), the pulse on the system's floor input, every LumbarSpine output and the seat's
    (by our names, in SI: ``ports``, from ``roles`` when not given) recorded at each communication
    point."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver

    if duration is None:
        duration = p.duration + RUN_TAIL
    n = int(round(duration / step))
    if n < 1:
        raise CosimError(f"run length {duration:g} s is shorter than one communication step ({step:g} s)")
    ids = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = {c: {v.name.decode(): (v.reference, v.type) for v in ex.slave_variables(i)} for c, i in ids.items()}
    for comp, given in initial.items():
        _set_initial(ex, ids[comp], refs[comp], given, comp)
    ports = {**(roles(system)[2] if ports is None else ports), **system.reported}
    occ_values = {**system.parameters.get(occ, {}), **initial.get(occ, {})}
    manip = CosimManipulator.create_override()
    ex.add_manipulator(manip)
    obs = CosimObserver.create_time_series(buffer_size=n + 2)
    ex.add_observer(obs)
    occ_names = output_names(lumbar_spine_variables(), real_only=True)
    seat_names = list(ports)
    series = [(ids[occ], refs[occ][k][0]) for k in occ_names]
    series += [(ids[seat], refs[seat][ports[k][0]][0]) for k in seat_names]
    for idx, vr in series:
        obs.start_time_series(idx, vr, CosimVariableType.REAL)
    t = np.arange(n + 1) * step
    floor = p.az(t[:-1] + 0.5 * step)
    f_comp, f_port, f_factor, f_offset = system.floor
    f_index, vr_floor = ids[f_comp], [refs[f_comp][f_port][0]]
    fed = (floor - f_offset) / f_factor  # in the floor input's unit
    # libcosim steps the FMUs on worker threads; FMUs that embed this Python (the pythonfmu backend,
    # a user's pythonfmu seat) take turns on its GIL: a short switch interval hands it over promptly
    switch = sys.getswitchinterval()
    sys.setswitchinterval(1e-5)
    t0 = time.perf_counter()
    try:
        for k in range(n):
            manip.slave_real_values(f_index, vr_floor, [float(fed[k])])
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
    seat_out = {k: ports[k][1] * seat_h[:, i] + ports[k][2] for i, k in enumerate(seat_names)}
    return CosimResult(_subject_name(occ_values.get("subject", 1)), _activation_name(occ_values.get("activation", 1)),
                       kind, p, step, t, np.concatenate([[0.0], floor]),
                       {k: occ_h[:, i] for i, k in enumerate(occ_names)}, seat_out, wall, system=loaded,
                       seat_fmu=Path(system.components[seat]).name, ssp=ssp)


def _occupant_fmu(fmu_dir: "str | Path | None", progress=None) -> Path:
    """LumbarSpine.fmu (FMI 2.0) in ``fmu_dir``, or built into a temporary folder."""
    return _fmu_dir(fmu_dir, None, progress) / "LumbarSpine.fmu"


def seat_fmu_ssp(seat_fmu: "str | Path", out: "str | Path", subject: "str | int" = "M50",
                 activation: str = DEFAULT_ACTIVATION, *, mapping: "str | dict | None" = None,
                 step: float = COSIM_STEP, fmu_dir: "str | Path | None" = None,
                 seat_params: dict | None = None, progress=None) -> tuple[Path, list[str]]:
    """Write the SSP package ``out`` that couples the user's ``seat_fmu`` (its ports mapped by
    ``mapping``, checked by ``byo_seat.check_seat_fmu``) to LumbarSpine.fmu, with the occupant's
    subject and activation and the seat's ``seat_params`` (its own parameter names) bound as
    parameter sets; returns its path and the port checks' notes."""
    from .byo_seat import seat_fmu_system
    from .ssp import write_ssp

    _check_step(step)
    system, notes = seat_fmu_system(seat_fmu, _occupant_fmu(fmu_dir, progress), mapping, step,
                                    occupant_parameters(subject, activation), seat_params)
    return write_ssp(system, out), notes


def cosim_seat_fmu(seat_fmu: "str | Path", pulse: "str | Pulse" = "faa-25.562-b1", subject: "str | int" = "M50",
                   activation: str = DEFAULT_ACTIVATION, *, mapping: "str | dict | None" = None,
                   step: float = COSIM_STEP, duration: float | None = None, fmu_dir: "str | Path | None" = None,
                   seat_params: dict | None = None, progress=None) -> CosimResult:
    """Couple the user's ``seat_fmu`` to LumbarSpine.fmu and run the pair in libcosim with
    ``pulse`` on the seat's floor input (written as an SSP by ``seat_fmu_ssp``, run by
    ``cosim_ssp``). The seat should start at rest under the occupant's static force, which the
    JSON gives (``occupant_static_load_N``)."""
    with tempfile.TemporaryDirectory(prefix="lumbar_fmu_byo_") as tmp:
        ssp, notes = seat_fmu_ssp(seat_fmu, Path(tmp) / "SeatFmuLumbarSpine.ssp", subject, activation,
                                  mapping=mapping, step=step, fmu_dir=fmu_dir, seat_params=seat_params,
                                  progress=progress)
        r = cosim_ssp(ssp, pulse, step=step, duration=duration)
    r.ssp = None
    r.extra.update({"notes": notes, "occupant_static_load_N": static_seat_force(subject, activation)})
    return r
