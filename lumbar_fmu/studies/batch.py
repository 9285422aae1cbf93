"""Batch runner: many cases through the same Numba core, one tidy table of inputs and responses.

A case is a flat dict of inputs:

- ``experiment``: ``seated`` (the occupant on ``pulse``; with a ``seat`` other than rigid the pulse
  drives the floor) or ``subfailure`` (the study's potted-spine 3 mm sacral displacement, Cox,
  chapter 5, here with the musculature and the IAP unless ``muscles`` is off);
- ``subject``, ``activation``, ``muscles``, ``iap``; seated: ``backrest`` (default on) and
  ``posture_control`` (default: on with the musculature), as ``experiments.seated.run``;
- ``pulse`` (a pulse spec; ``{g}`` in it is filled from the case's ``g``), ``pulse_scale``,
  ``duration`` (s; default the pulse plus 150 ms, 40 ms for the potted spine), ``dt`` (the internal
  step, s; default the model's; checked against the model's stable limit unless ``dt_checked``);
- ``seat`` and its parameters as ``seat.<name>``;
- any of the 28 study variables (``parameters.study_variables``) by name.

``run_cases`` returns a pandas DataFrame: one row per case, the inputs then the responses (peak,
minimum and time of each joint's Fz, Fx and My; IAP peak and minimum; torso and pelvis
acceleration peaks; T12/L1 risk; DRIz; lumbar load; seat stroke and energy; status). Models that
are the same in several cases (a population or seat sweep) are built and equilibrated once per
process and reset between cases; only the integration then runs per case.
"""
from __future__ import annotations

from collections.abc import Callable
import math
from collections import OrderedDict

import numpy as np

from .. import checks
from ..analysis.risk import driz_from_peak, t12l1_risk
from ..analysis.summary import track_peaks
from seats.parameters import SeatError, check_kind, values

from ..errors import CaseError, LumbarFmuError, require, seat_error
from ..experiments.potted import potted_simulation, sacral_input
from ..experiments.pulses import parse_pulse
from ..kernels.layout import (
    J_L5S1, J_T12L1, NJ, SEAT_E, SEAT_P, TR_BOTTOM, TR_DRI_XMAX, TR_MAX_COMPRESSION, TR_MIN_IAP,
    TR_PEAK_IAP, TR_PELVIS_AZ, TR_SEAT_FEL, TR_T_TORSO, TR_TORSO_AZ,
)
from ..model.assembly import design_occupant_mass
from ..model.occupant import DEFAULT_ACTIVATION, Occupant
from ..model.study_parameters import model_parameters
from ..parameters import constants as C
from ..parameters.anatomy import CONTRACT_JOINTS, JOINT_NAMES
from ..parameters.study_variables import study_variables
from ..parameters.subjects import get_subject
from ..solve import disk_cache
from ..solve.cache import cached_simulation
from ..solve.inputs import input_table
from ..solve.lanes import LANES, advance_many
from ..solve.lanes import structure as lane_structure
from ..solve.simulation import Simulation

__all__ = ["CaseError", "check_case", "check_cases", "run_case", "run_cases"]

EXPERIMENTS = ("seated", "subfailure")
DEFAULTS = {"experiment": "seated", "subject": "M50", "activation": DEFAULT_ACTIVATION, "muscles": True,
            "iap": True, "pulse": "halfsine:10g:100ms", "pulse_scale": 1.0, "seat": "rigid", "backrest": True,
            "posture_control": None}
#: simulations kept per process (a model's arrays and its static equilibrium), least recently used out
CACHE_SIZE = 64
#: the potted spine's run (s): the sacral pulse (24 ms) and its rebound
POTTED_DURATION = 0.040
_VARIABLES = {v.name for v in study_variables()}
#: the study variables of the occupant's geometry and mass distribution, at their nominal values:
#: a seated case off them gets its own activation state (``own_state``)
_POSTURE_NOMINAL = {v.name: v.nominal for v in study_variables()
                    if v.name.startswith("CG") or v.name in ("torsox", "torsoz", "VmassSF", "InertSF")}
_states: "OrderedDict[tuple, object]" = OrderedDict()
_inputs_cache: "OrderedDict[tuple, tuple]" = OrderedDict()
#: the inputs of the cases found runnable (``check_case``), oldest out
_checked: "OrderedDict[tuple, None]" = OrderedDict()


def _split(case: dict) -> tuple[dict, dict, dict]:
    c = {**DEFAULTS, **case}
    seat_params = {k[5:]: float(v) for k, v in c.items() if k.startswith("seat.")}
    variables = {k: float(v) for k, v in c.items() if k in _VARIABLES}
    return c, seat_params, variables


def _pulse_spec(c: dict) -> str:
    spec = str(c["pulse"]) if c["experiment"] == "seated" else "sacral-3mm"
    if "{" in spec:
        try:
            spec = spec.format(**c)
        except (KeyError, IndexError) as exc:
            raise CaseError(f"pulse {spec!r} names {{{exc.args[0]}}} but the case gives no "
                            f"{exc.args[0]!r}") from None
        except ValueError as exc:
            raise CaseError(f"pulse {spec!r}: {exc}") from None
    return spec


def check_case(case: dict) -> None:
    """Raise an error naming what makes ``case`` unrunnable (before anything runs): the experiment,
    subject, activation, pulse and its placeholders, numbers, duration, step, seat and parameters.
    A case whose inputs (all but its ``case`` number) were found runnable before is not checked
    again: a sweep's cases repeat a few distinct inputs."""
    if not isinstance(case, dict):
        raise CaseError(f"a case is a table of inputs, got {case!r}")
    try:
        key = tuple(sorted((k, v) for k, v in case.items() if k != "case"))
        known = key in _checked
    except TypeError:  # an unhashable input: checked every time (and refused below if it is bad)
        key, known = None, False
    if known:
        return
    _check(case)
    if key is not None:
        _checked[key] = None
        if len(_checked) > 64 * CACHE_SIZE:
            _checked.popitem(last=False)


def _check(case: dict) -> None:
    try:
        c, seat_params, variables = _split(case)
    except (TypeError, ValueError) as exc:
        raise CaseError(f"a seat parameter or study variable is not a number ({exc})") from None
    if c["experiment"] not in EXPERIMENTS:
        raise CaseError(f"unknown experiment {c['experiment']!r}: accepted {', '.join(EXPERIMENTS)}")
    subject = get_subject(c["subject"])
    Occupant(subject.name, c["activation"], bool(c["muscles"]), bool(c["iap"])).targets()
    checks.in_range("pulse_scale", c["pulse_scale"], -10.0, 10.0)
    if c["experiment"] == "seated":
        parse_pulse(_pulse_spec(c))
    if c.get("duration") is not None:
        checks.in_range("duration", c["duration"], 0.0, C.MAX_DURATION, "s", error=CaseError, low_open=True)
    if c.get("dt") is not None and not (isinstance(c["dt"], float) and math.isnan(c["dt"])):
        checks.in_range("dt", c["dt"], *C.DT_RANGE, "s", error=CaseError)
    try:
        if c["seat"] != "rigid" and c["experiment"] != "seated":
            raise CaseError(f"a {c['seat']} seat needs the seated experiment")
        values(check_kind(c["seat"]), design_occupant_mass(), **seat_params)
    except SeatError as exc:
        raise seat_error(exc) from None
    model_parameters(variables)


def check_cases(cases: list[dict]) -> None:
    """Check every case (``check_case``); CaseError with one line per kind of error (how many cases,
    the first of them) when any cannot run."""
    kinds: dict[str, list] = {}
    for k, case in enumerate(cases):
        try:
            check_case(case)
        except (LumbarFmuError, ValueError, TypeError) as exc:
            key = f"{type(exc).__name__}: {str(exc)[:40]}"
            kinds.setdefault(key, [case.get("case", k) if isinstance(case, dict) else k, exc, 0])[2] += 1
    if kinds:
        n = sum(v[2] for v in kinds.values())
        lines = [f"{count} case(s), first case {first}: {type(exc).__name__}: {exc}"
                 for first, exc, count in kinds.values()]
        raise CaseError(f"{n} of {len(cases)} cases cannot run:\n  " + "\n  ".join(lines))


def _simulation(c: dict, seat_params: dict, variables: dict) -> Simulation:
    boundary = "seated" if c["experiment"] == "seated" else "potted"
    dt = c.get("dt")
    dt = None if dt is None or (isinstance(dt, float) and math.isnan(dt)) else float(dt)
    key = ("case", boundary, c["subject"], str(c["activation"]), bool(c["muscles"]), bool(c["iap"]), c["seat"],
           tuple(sorted(seat_params.items())), tuple(sorted(variables.items())), dt,
           bool(c.get("dt_checked", False)), bool(c["backrest"]), _control(c))
    return cached_simulation(key, lambda: _make_simulation(c, seat_params, variables, boundary, dt))


def _make_simulation(c: dict, seat_params: dict, variables: dict, boundary: str, dt: float | None) -> Simulation:
    joints, muscles, body = model_parameters(variables)
    subject = get_subject(c["subject"]).name
    activation = own_state(c, subject, variables, joints, muscles, body)
    occ = Occupant(subject, activation, bool(c["muscles"]), bool(c["iap"]))
    # a study's own step (sensitivity.study_step) was checked at the stiffest corner of its ranges
    check_dt = not c.get("dt_checked", False)
    # a sampled case (study variables) is a model of its own: not worth a file
    disk = not variables
    if boundary == "potted":
        return potted_simulation(occ, dt, check_dt, joints=joints, muscle_params=muscles, body=body, disk=disk)
    model = occ.model(boundary, joints=joints, muscle_params=muscles, body=body, seat=c["seat"],
                      seat_params=seat_params or None, backrest=bool(c["backrest"]), posture_control=_control(c))
    return Simulation(model, dt, check_dt=check_dt, disk=disk)


def _control(c: dict) -> bool:
    """Whether a case's postural control is on: as given, else on with the musculature."""
    pc = c.get("posture_control")
    if pc is None or (isinstance(pc, float) and math.isnan(pc)):
        return bool(c["muscles"])
    return bool(pc)


def own_state(c: dict, subject: str, variables: dict, joints: object, muscles: object, body: object) -> object:
    """The activation of a case: a seated case with the musculature whose geometry or mass
    distribution differs from the nominal (``_POSTURE_NOMINAL``) holds its posture with its own
    relaxed or tensed state, found by the study's optimisation for its body (``activation.optimise``,
    kept per distinct sample in memory and on disk, ``solve.disk_cache``); any other case takes its
    named state."""
    act = c["activation"]
    if (c["experiment"] != "seated" or not c["muscles"] or act not in ("relaxed", "tensed")
            or all(variables.get(k, v) == v for k, v in _POSTURE_NOMINAL.items())):
        return act
    key = (subject, act, tuple(sorted(variables.items())))
    if key not in _states:
        from ..experiments.activation import optimise

        def solve() -> object:
            r = optimise(subject, act, muscles, body=body, joints=joints)
            # a state that does not hold the standing posture is no better than the named one
            return [float(a) for a in r.activations] if r.check.ok else act

        _states[key] = disk_cache.remembered("activation-state", (key, repr((muscles, body, joints))), solve)
        if len(_states) > CACHE_SIZE:
            _states.popitem(last=False)
    return _states[key]


def _inputs(c: dict, sim: Simulation) -> tuple[np.ndarray, float]:
    spec = _pulse_spec(c)
    key = (spec, float(c["pulse_scale"]), c.get("duration"), sim.dt, sim.accelerometer_input, sim.gravity)
    hit = _inputs_cache.get(key)
    if hit is None:
        hit = _make_inputs(c, spec, sim)
        hit[0].flags.writeable = False  # shared between the cases that use it
        _inputs_cache[key] = hit
        if len(_inputs_cache) > 4 * CACHE_SIZE:
            _inputs_cache.popitem(last=False)
    return hit


def _make_inputs(c: dict, spec: str, sim: Simulation) -> tuple[np.ndarray, float]:
    if c["experiment"] == "subfailure":
        duration = float(c.get("duration", POTTED_DURATION))
        return sacral_input(C.POTTED_SUBFAILURE_D, duration, sim.dt)[1], duration
    p = parse_pulse(spec)
    duration = checks.in_range("duration", c.get("duration", p.duration + C.RUN_TAIL), 0.0,
                               C.MAX_DURATION, "s", error=CaseError, low_open=True)
    scale = float(c["pulse_scale"])
    _, ain = input_table(lambda t: scale * p.az(t), lambda t: scale * p.ax(t), duration, sim.dt)
    checks.accelerations(ain[:, 0], ain[:, 1], f"case pulse {spec}")
    ain[:, 0] = sim.kinematic(ain[:, 0])
    return ain, duration


def _prepare(case: dict) -> tuple:
    """A case made ready to integrate: (its inputs, its simulation at rest, its input table, the
    duration)."""
    check_case(case)
    c, seat_params, variables = _split(case)
    sim = _simulation(c, seat_params, variables)
    ain, duration = _inputs(c, sim)
    return c, sim, ain, duration


def _responses(c: dict, sim: Simulation, state: object, status: int, duration: float) -> dict:
    """The responses of a case whose run ended in ``state`` with ``status``; a run that left the
    valid range raises its ModelRangeError."""
    if status:
        sim.restore_from(state)
        raise sim.range_error(status)
    tr = state.track
    y = state.y
    out: dict = {}
    peaks = track_peaks(tr)
    for name in CONTRACT_JOINTS:
        j = JOINT_NAMES.index(name)
        # column names: the peak of each load is "<joint>.<load>_peak", the rest keep their key
        out.update({f"{name}.{k}_peak" if k in ("Fz", "Fx", "My") else f"{name}.{k}": peaks[k][j]
                    for k in peaks})
    seated = c["experiment"] == "seated"
    peak = float(peaks["Fz"][J_T12L1])
    out.update({
        "iap_peak": tr[TR_PEAK_IAP], "iap_min": tr[TR_MIN_IAP],
        "torso_az_peak": tr[TR_TORSO_AZ] if seated else math.nan,
        "t_torso_az": tr[TR_T_TORSO] if seated else math.nan,
        "pelvis_az_peak": tr[TR_PELVIS_AZ] if seated else math.nan,
        "risk_T12L1": float(t12l1_risk(peak, c["subject"])),
        "DRIz": driz_from_peak(float(tr[TR_DRI_XMAX])) if seated else math.nan,
        "lumbar_load_peak": peaks["Fz"][J_L5S1],
        "max_compression_mm": float(np.max(tr[TR_MAX_COMPRESSION:TR_MAX_COMPRESSION + NJ])) * 1e3,
        "seat_stroke_m": y[SEAT_P], "seat_energy_J": y[SEAT_E],
        "seat_force_peak": tr[TR_SEAT_FEL] if c["seat"] != "rigid" else math.nan,
        "seat_bottomed": bool(tr[TR_BOTTOM] > 0.5),
        "duration_s": duration, "dt_s": sim.dt, "status": 0,
        # whether the case held its posture with a state of its own (``own_state``)
        "own_state": bool(c["muscles"]) and not np.array_equal(
            sim.model.targets, Occupant(c["subject"], c["activation"], True, bool(c["iap"])).targets()),
    })
    return {k: (float(v) if isinstance(v, (np.floating, float)) else v) for k, v in out.items()}


def run_case(case: dict) -> dict:
    """Responses of one case (see the module docstring), by the single-case integrator."""
    c, sim, ain, duration = _prepare(case)
    status = sim.advance(ain)
    return _responses(c, sim, sim.state, status, duration)


#: the fewest cases of one model structure worth a block of lanes (``solve.lanes``): a block costs
#: about as much as this many cases one by one (benchmarks/bench_lanes.py); fewer run one by one
MIN_BLOCK = 9


def _integrate(ready: list[tuple]) -> list[tuple]:
    """(status, final state) of each prepared case: side by side (``solve.lanes``) where LANES
    cases of a structure fill a block, else, and for the rest of a structure's cases that fill
    less than MIN_BLOCK lanes, one by one."""
    groups: dict[tuple, list[int]] = {}
    for i, (_, sim, _, _) in enumerate(ready):
        groups.setdefault(lane_structure(sim), []).append(i)
    results: list = [None] * len(ready)
    side, alone = [], []
    for idx in groups.values():
        cut = len(idx) - len(idx) % LANES
        if len(idx) % LANES >= MIN_BLOCK:
            cut = len(idx)
        side += idx[:cut]
        alone += idx[cut:]
    if side:
        for i, r in zip(side, advance_many([ready[i][1] for i in side], [ready[i][2] for i in side])):
            results[i] = r
    for i in alone:
        sim, ain = ready[i][1], ready[i][2]
        sim.reset()
        status = sim.advance(ain)
        results[i] = (status, sim.state.copy())
    return results


def run_cases(cases: list[dict], progress: Callable | None = None) -> object:
    """Run ``cases`` in this process; returns a DataFrame with the inputs and the responses.
    Cases of one model structure (a sweep's pulses, a sensitivity study's samples) are integrated
    side by side (``solve.lanes``: the same numbers as ``run_case``, faster). ``progress``: an
    optional callable called with the number of cases finished so far."""
    pd = require("pandas", "studies")

    errors: dict[int, str] = {}
    ready: list[tuple] = []
    where: list[int] = []
    for i, case in enumerate(cases):
        try:
            ready.append(_prepare(case))
            where.append(i)
        except (LumbarFmuError, ValueError, RuntimeError) as exc:  # one bad case must not lose the others
            errors[i] = f"{type(exc).__name__}: {exc}"
    done: dict[int, dict] = {}
    for i, (c, sim, _, duration), (status, state) in zip(where, ready, _integrate(ready)):
        try:
            done[i] = _responses(c, sim, state, status, duration)
        except (LumbarFmuError, ValueError, RuntimeError) as exc:
            errors[i] = f"{type(exc).__name__}: {exc}"
    rows = []
    for i, case in enumerate(cases):
        rows.append({**case, **done[i], "error": ""} if i in done else {**case, "status": -1, "error": errors[i]})
        if progress is not None:
            progress(i + 1)
    return pd.DataFrame(rows)
