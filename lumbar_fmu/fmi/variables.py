"""Every FMU's variables: names, units, descriptions and ranges (the FMU contract; docs/fmu.md, "The ports").

One table per FMU (``lumbar_spine_variables``, ``seat_variables``) serves the FMU's registration of
its variables, its parameter checks, the build's ``modelDescription.xml`` (units, min/max,
descriptions), the hosts' output lists and the co-simulation's port checks, so none can drift from
another. Pure data: no Numba here.
"""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import cache

from seats.parameters import PARAMETERS, check_kind, values

from ..analysis.dose import DAILY_EXPOSURE, DAILY_EXPOSURE_RANGE
from ..model.assembly import design_occupant_mass
from ..parameters import constants as C
from ..parameters.activation_states import ACTIVATION_CODES
from ..parameters.anatomy import CONTRACT_JOINTS, GROUPS
from ..parameters.subjects import SUBJECT_CODES

#: Unit definitions: name -> SI base-unit exponents.
UNITS = {
    "m/s2": {"m": 1, "s": -2},
    "N": {"kg": 1, "m": 1, "s": -2},
    "N.m": {"kg": 1, "m": 2, "s": -2},
    "Pa": {"kg": 1, "m": -1, "s": -2},
    "MPa": {"kg": 1, "m": -1, "s": -2, "factor": 1e6},
    "m": {"m": 1},
    "m/s": {"m": 1, "s": -1},
    "s": {"s": 1},
    "J": {"kg": 1, "m": 2, "s": -2},
    "kg": {"kg": 1},
    "m2": {"m": 2},
    "Hz": {"s": -1},
    "N/m": {"kg": 1, "s": -2},
    "N.s/m": {"kg": 1, "s": -1},
    "1": {},
}
#: FMI 3.0 display units: unit -> ((name, factor), ...), the first the variables' displayUnit;
#: display value = factor x value (standard gravity 9.80665 m/s2, ISO 80000-3)
DISPLAY_UNITS = {
    "m/s2": (("g", 1.0 / C.STANDARD_GRAVITY),),
    "N": (("kN", 1e-3),),
    "N.m": (("kN.m", 1e-3),),
    "Pa": (("kPa", 1e-3), ("mmHg", 1.0 / 133.322387415)),
    "m": (("mm", 1e3),),
    "m/s": (("km/h", 3.6),),
}


@dataclass(frozen=True)
class Variable:
    """One FMU variable as the contract gives it."""

    name: str
    type: str  # Real, Integer, Boolean
    causality: str  # input, parameter, output
    variability: str  # continuous, fixed, discrete
    description: str
    unit: str | None = None
    start: float | int | bool | None = None
    min: float | None = None
    max: float | None = None
    #: the accepted values of an enumeration, as a message names them ("1 (M50), 2 (F50), ...")
    choices: str | None = None


_G = C.MAX_SEAT_ACCELERATION
#: LumbarSpine's injury and interface outputs: name, unit, description
_OCCUPANT_OUTPUTS = (
    ("T12L1.Fz_peak", "N", "running maximum of T12L1.Fz since t = 0"),
    ("risk.T12L1", "1", "Weibull T12/L1 fracture probability at T12L1.Fz_peak, for the chosen subject"),
    ("DRIz", "1", "Dynamic Response Index of the seat input so far (18: ~5 % risk; AEP-55 limit 17.7)"),
    ("lumbar_load_peak", "N", "running maximum pelvis-lumbar compression (L5S1), 14 CFR 25.562 limit "
                              f"{C.FAA_LUMBAR_LIMIT:.0f} N"),
    ("iap.p", "Pa", "intra-abdominal pressure (gauge; 0 when iap is off)"),
    ("seat.Fz", "N", "force the occupant exerts on the seat pan, positive down (for coupling)"),
    ("torso.az", "m/s2", "upper torso vertical acceleration"),
    ("pelvis.az", "m/s2", "pelvis vertical acceleration"),
)


#: LumbarSpine's backrest and postural-control outputs: name, unit, description
_POSTURE_OUTPUTS = (
    ("backrest.Fx", "N", "backrest's normal force on the torso, forward positive (0 without a backrest)"),
    ("backrest.Fz", "N", "backrest's friction force on the torso, up positive"),
    ("control.torso", "1", "postural controller's delayed torso-pitch command: the activation added to "
                           "each extensor on that channel (flexors: subtracted), before the 0-1 bound"),
    ("control.lumbar", "1", "postural controller's delayed lumbar-curvature command (as control.torso)"),
    ("dose.D", "MPa", "shock dose so far, (sum of the sixth powers of the peaks of dynamic compressive "
                      "stress)^(1/6), at the lumbar level where it is largest (ISO 2631-5 from the "
                      "model's own forces)"),
    ("dose.Sed", "MPa", "ISO 2631-5 daily equivalent static compression dose: dose.D scaled from the "
                        "time so far to dose.daily_exposure (0.5 MPa: low, 0.8 MPa: high probability of "
                        "an adverse health effect)"),
)


#: the levels whose load paths LumbarSpine outputs, and the paths (analysis.load_paths): the axial
#: force across the level's cut through each, along the joint's axis, compression positive
LOAD_PATH_JOINTS = ("T12L1", "L5S1")
LOAD_PATH_OUTPUTS = (
    ("muscles", "axial force of the muscle strands across the level (negative: they pull, adding to Fz)"),
    ("tissue", "axial force of the passive trunk tissue across the level"),
    ("iap", "axial force the intra-abdominal pressure carries across the level"),
    ("abdomen", "axial force of the abdominal contents' ties across the level"),
    ("total", "whole axial load across the level: Fz plus the four paths"),
)


@cache
def lumbar_spine_variables() -> tuple[Variable, ...]:
    """Every variable of LumbarSpine.fmu, in value-reference order."""
    v = [
        Variable("seat.az", "Real", "input", "continuous",
                 "seat-pan vertical acceleration, kinematic (0 at rest, unless accelerometer_input), "
                 f"positive up; accepted |a| <= {_G:.0f} m/s2 (500 g)", "m/s2", 0.0, -_G, _G),
        Variable("seat.ax", "Real", "input", "continuous",
                 "seat-pan fore-aft acceleration, positive forward (0 if unused)", "m/s2", 0.0, -_G, _G),
        Variable("subject", "Integer", "parameter", "fixed", "subject: 1 = M50, 2 = F50, 3 = F85",
                 None, 1, 1, 3, ", ".join(f"{c} ({n})" for n, c in SUBJECT_CODES.items())),
        Variable("activation", "Integer", "parameter", "fixed",
                 "muscle activation: 0 = no active muscle, 1 = relaxed, 2 = tensed, 3 = custom (act.*)",
                 None, 1, 0, 3, ", ".join(f"{k} ({n})" for k, n in ACTIVATION_CODES.items())),
    ]
    for g in GROUPS:
        v.append(Variable(f"act.{g}", "Real", "parameter", "fixed",
                          f"custom activation of muscle group {g} (activation = 3), 0 to 1", "1", 0.0,
                          0.0, 1.0))
    v += [
        Variable("muscles", "Boolean", "parameter", "fixed",
                 "active and passive musculature on (off: the bare osteoligamentous spine)", None, True),
        Variable("iap", "Boolean", "parameter", "fixed", "intra-abdominal pressure on", None, True),
        Variable("accelerometer_input", "Boolean", "parameter", "fixed",
                 "inputs include gravity (+1 g at rest), as an accelerometer reads", None, False),
        # the seated occupant's range (constants.GRAVITY_RANGE: where every variant initialises)
        Variable("gravity", "Real", "parameter", "fixed", "gravitational acceleration", "m/s2",
                 C.GRAVITY, *C.GRAVITY_RANGE),
        Variable("posture_control", "Boolean", "parameter", "fixed",
                 "closed-loop postural activation on top of the activation state: the torso's pitch "
                 "and the lumbar curvature from the rest posture fed back to the extensors and "
                 f"flexors (Geyer and Herr 2010 gains) through a {C.POSTURE_DELAY * 1e3:.0f} ms neural "
                 "delay (Radebold et al. 2000); no effect without muscles", None, True),
        Variable("backrest", "Boolean", "parameter", "fixed",
                 "an upright seat back touching the torso at rest, moving with the seat pan "
                 "(compression only, with friction)", None, True),
    ]
    v += [Variable(f"backrest.{name}", "Real", "parameter", "fixed", f"backrest {name}: {text}", unit,
                   default, low, high) for name, text, unit, (default, (low, high)) in (
        ("gap", "between the back and the backrest at rest", "m", (C.BACKREST_GAP, C.BACKREST_GAP_RANGE)),
        ("stiffness", "normal stiffness of the back on it (Van Toen et al. 2012 tissue)", "N/m",
         (C.BACKREST_STIFFNESS, C.BACKREST_STIFFNESS_RANGE)),
        ("damping", "normal damping of the back on it", "N.s/m", (C.BACKREST_DAMPING, C.BACKREST_DAMPING_RANGE)),
        ("friction", "friction coefficient of the back on it", "1", (C.BACKREST_FRICTION, C.BACKREST_FRICTION_RANGE)))]
    v.append(Variable("dose.daily_exposure", "Real", "parameter", "fixed",
                      "daily exposure the running shock dose is scaled to (dose.Sed)", "s",
                      DAILY_EXPOSURE, *DAILY_EXPOSURE_RANGE))
    for j in CONTRACT_JOINTS:
        v += [
            Variable(f"{j}.Fz", "Real", "output", "continuous",
                     f"{j} axial force in the lower body's joint frame, compression positive", "N"),
            Variable(f"{j}.Fx", "Real", "output", "continuous",
                     f"{j} anteroposterior shear, anterior positive", "N"),
            Variable(f"{j}.My", "Real", "output", "continuous", f"{j} flexion moment, flexion positive",
                     "N.m"),
        ]
    v += [Variable(name, "Real", "output", "continuous", text, unit) for name, unit, text in _OCCUPANT_OUTPUTS]
    for g in GROUPS:
        v.append(Variable(f"muscle.{g}", "Real", "output", "continuous",
                          f"tension of muscle group {g}, both sides (0 without muscles)", "N"))
    v += [
        Variable("valid", "Boolean", "output", "discrete",
                 "true while every joint stays inside its law's valid compression range"),
    ]
    for j in LOAD_PATH_JOINTS:
        v += [Variable(f"{j}.path.{p}", "Real", "output", "continuous", f"{j}: {text}", "N")
              for p, text in LOAD_PATH_OUTPUTS]
    v += [Variable(name, "Real", "output", "continuous", text, unit) for name, unit, text in _POSTURE_OUTPUTS]
    return tuple(v)


def lumbar_spine_arrays() -> tuple[tuple[str, str, str, tuple[str, ...]], ...]:
    """LumbarSpine's FMI 3.0 arrays, beside the scalars FMI 2.0 hosts use: (name, description, unit,
    the scalar outputs it gathers, T11/T12 to L5/S1)."""
    order = ", ".join(CONTRACT_JOINTS)
    return tuple((f"joints.{load}", f"{text} per level ({order})", unit, tuple(f"{j}.{load}" for j in CONTRACT_JOINTS))
                 for load, unit, text in (
                     ("Fz", "N", "axial force in the lower body's joint frame, compression positive"),
                     ("Fx", "N", "anteroposterior shear, anterior positive"),
                     ("My", "N.m", "flexion moment, flexion positive")))


#: modelIdentifier of each seat FMU
MODEL_IDENTIFIERS = {"rigid": "SeatRigid", "cushion": "SeatCushion", "stroking": "SeatStroking",
                     "suspension": "SeatSuspension"}
#: the seat FMUs' parameters besides the seat's own: occupant load, payload, gravity
SEAT_LOADING = ("occupant_static_load", "payload_mass", "gravity")


def design_static_load() -> float:
    """The design occupant's static force on the seat pan (N): the default occupant_static_load,
    under which a seat FMU starts at rest (LumbarSpine's M50 static seat.Fz)."""
    return design_occupant_mass() * C.GRAVITY


def max_occupant_force() -> float:
    """Largest occupant force accepted on the pan (N): 100 times the design occupant's weight."""
    return 100.0 * design_static_load()


@cache
def seat_variables(kind: str) -> tuple[Variable, ...]:
    """Every variable of the seat FMU of ``kind``, in value-reference order (ports ``floor.az`` and
    ``occupant.Fz`` in; ``seat.az`` to LumbarSpine's ``seat.az``, ``seat.vz``, ``seat.z`` out; every
    seat parameter with its range; the stroking seat's ``stroke_used``/``energy_absorbed``, every
    seat but the rigid one ``bottomed``)."""
    kind = check_kind(kind)
    f_max = max_occupant_force()
    defaults = values(kind, design_occupant_mass())
    v = [
        Variable("floor.az", "Real", "input", "continuous",
                 f"floor/vehicle vertical acceleration, kinematic (0 at rest), positive up; accepted "
                 f"|a| <= {_G:.0f} m/s2 (500 g)", "m/s2", 0.0, -_G, _G),
        Variable("occupant.Fz", "Real", "input", "continuous",
                 "occupant force on the seat pan, positive down (from LumbarSpine seat.Fz)", "N",
                 design_static_load(), -f_max, f_max),
    ]
    for p in PARAMETERS[kind]:
        v.append(Variable(p.name, "Real", "parameter", "fixed", f"{p.name.replace('_', ' ')}: {p.source}",
                          p.unit, defaults[p.name], p.low, p.high))
    v += [
        Variable("occupant_static_load", "Real", "parameter", "fixed",
                 "the occupant's static force on the pan, under which the seat starts at rest: "
                 "LumbarSpine's static seat.Fz (default: the M50 occupant's; lumbar-fmu cosim sets "
                 "it per subject)", "N",
                 design_static_load(), 0.0, f_max),
        Variable("payload_mass", "Real", "parameter", "fixed",
                 "rigid mass moving with the pan, for the seat alone (0 when an occupant FMU is "
                 "coupled)", "kg", 0.0, 0.0, 500.0),
        Variable("gravity", "Real", "parameter", "fixed", "gravitational acceleration", "m/s2",
                 C.GRAVITY, 0.0, C.GRAVITY_MAX),
        Variable("extrapolate_occupant_force", "Boolean", "parameter", "fixed",
                 "ramp occupant.Fz over each step at the rate of its last two values instead of "
                 "holding it (first-order input extrapolation against the lag of explicit "
                 "co-simulation)", None, True),
        Variable("seat.az", "Real", "output", "continuous",
                 "seat-pan vertical acceleration, kinematic, positive up (to LumbarSpine seat.az)",
                 "m/s2"),
        Variable("seat.vz", "Real", "output", "continuous",
                 "seat-pan vertical velocity relative to the floor, positive up", "m/s"),
        Variable("seat.z", "Real", "output", "continuous",
                 "seat-pan displacement relative to the floor, positive up (negative: compressed)",
                 "m"),
        Variable("seat.force", "Real", "output", "continuous",
                 "force of the seat element on the pan, positive up (the rigid seat: the floor's "
                 "reaction on pan and occupant)", "N"),
    ]
    if kind == "stroking":
        v += [
            Variable("stroke_used", "Real", "output", "continuous", "energy-absorber stroke used", "m"),
            Variable("energy_absorbed", "Real", "output", "continuous", "energy absorbed by the stroke", "J"),
        ]
    if kind != "rigid":
        v.append(Variable("bottomed", "Boolean", "output", "discrete",
                          "true while the seat is bottomed out or at an end stop"))
    return tuple(v)


#: modelIdentifier of each seat-plus-occupant FMU (the occupant on the seat, one monolithic solve)
SYSTEM_IDENTIFIERS = {kind: f"LumbarSpine{kind.capitalize()}" for kind in MODEL_IDENTIFIERS}
#: the seat's parameters in a seat-plus-occupant FMU: ``seat.<parameter>``
SEAT_PARAMETER_PREFIX = "seat."
#: the seat's outputs in a seat-plus-occupant FMU (those of the seat FMU of its kind)
SEAT_OUTPUTS = ("seat.az", "seat.vz", "seat.z", "seat.force", "stroke_used", "energy_absorbed", "bottomed")


@cache
def seated_system_variables(kind: str) -> tuple[Variable, ...]:
    """Every variable of the seat-plus-occupant FMU of seat ``kind`` (``LumbarSpine<Seat>.fmu``), in
    value-reference order: the floor's accelerations in (``floor.az``, ``floor.ax``, in place of
    LumbarSpine's seat.az and seat.ax), LumbarSpine's parameters, the seat's (``seat.<name>``, with
    their ranges and sources), LumbarSpine's outputs, then the seat's (pan acceleration, velocity
    and displacement, element force, and where the seat has them stroke, energy, bottomed)."""
    kind = check_kind(kind)
    occupant = lumbar_spine_variables()
    seat = {v.name: v for v in seat_variables(kind)}
    v = [Variable("floor.az", "Real", "input", "continuous",
                  "floor/vehicle vertical acceleration under the seat, kinematic (0 at rest, unless "
                  f"accelerometer_input), positive up; accepted |a| <= {_G:.0f} m/s2 (500 g)", "m/s2", 0.0, -_G, _G),
         Variable("floor.ax", "Real", "input", "continuous",
                         "floor/vehicle fore-aft acceleration, positive forward (0 if unused): the "
                         "occupant's, the seat carrying no fore-aft load", "m/s2", 0.0, -_G, _G)]
    v += [x for x in occupant if x.causality == "parameter"]
    v += [Variable(SEAT_PARAMETER_PREFIX + p.name, "Real", "parameter", "fixed", seat[p.name].description,
                   p.unit, seat[p.name].start, p.low, p.high) for p in PARAMETERS[kind]]
    v += [x for x in occupant if x.causality == "output"]
    v += [seat[name] for name in SEAT_OUTPUTS if name in seat]
    return tuple(v)


def output_names(variables: Iterable, real_only: bool = False) -> list[str]:
    """The outputs of a variable table, in value-reference order (``real_only``: the Real ones)."""
    return [v.name for v in variables if v.causality == "output" and (v.type == "Real" or not real_only)]
