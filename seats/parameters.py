"""Seat models as pure-data parameter sets (shared/spec/seats-and-pulses.md).

Every seat is one moving mass (the pan, bucket or cushion top the occupant sits on) on one element
between it and the floor:

- ``rigid``: the pan moves with the floor (its mass only adds to the floor's reaction).
- ``cushion``: a foam cushion on a rigid pan: the cushion top (cover and upper foam) on a nonlinear
  foam element that densifies and bottoms out on the pan.
- ``stroking``: an energy-absorbing crash seat: the bucket strokes down its rails at the limit load
  of its energy absorber once the load exceeds it, until an end stop.
- ``suspension``: a shock-mitigating seat: the pan on a spring and damper with end stops.

Each parameter carries its unit, valid range and source. ``seat_parameters`` validates user values
and returns the flat array the kernels take (``elements.py``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

GRAVITY = 9.80665
#: Seat-borne mass of the M50 occupant model (kg): the LumbarSpine seated model's total mass, 48.373 kg
#: (pelvis/thighs, spine, abdomen, upper torso), the default effective occupant mass of the seats.
OCCUPANT_SEAT_MASS = 48.373

KINDS = ("rigid", "cushion", "stroking", "suspension")
RIGID, CUSHION, STROKING, SUSPENSION = range(4)

# flat parameter layout (seat array)
(SP_KIND, SP_MASS, SP_K, SP_C, SP_LIMIT, SP_STROKE, SP_STOP_K, SP_STOP_C, SP_LOWER, SP_UPPER,
 SP_THICK, SP_AREA, SP_E, SP_EPSD, SP_NEXP, SP_EPSB, SP_KB, SP_S0) = range(18)
NSP = 18


class SeatError(ValueError):
    """A seat that does not exist or a seat parameter outside its valid range."""


@dataclass(frozen=True)
class Param:
    name: str
    value: float
    unit: str
    low: float
    high: float
    source: str


PARAMETERS: dict[str, tuple[Param, ...]] = {
    "rigid": (
        Param("pan_mass", 8.0, "kg", 0.5, 50.0,
              "chosen: aluminium pan and frame of a transport-aircraft seat place, ~8 kg"),
    ),
    "cushion": (
        Param("pan_mass", 1.0, "kg", 0.1, 10.0,
              "chosen: cover and upper foam moving with the occupant, ~1 kg"),
        Param("thickness", 0.08, "m", 0.02, 0.20,
              "chosen: aircraft seat cushions 5-10 cm (FAA AC 25.562-1B cushion tests)"),
        Param("area", 0.12, "m2", 0.03, 0.40,
              "chosen: loaded buttock-thigh contact area of a seated adult, ~0.1-0.15 m2 (Hubbard 1993)"),
        Param("modulus", 25.0e3, "Pa", 5.0e3, 500.0e3,
              "chosen: compressive modulus of flexible polyurethane seat foam, 10-100 kPa (Gibson and "
              "Ashby 1997, Cellular Solids); 25 kPa sinks the M50 occupant ~1.5 cm (19 % strain)"),
        Param("densification_strain", 0.75, "1", 0.4, 0.95,
              "Gibson and Ashby 1997: densification strain ~1 - 1.4 rho*/rho_s, 0.7-0.8 for seat foam"),
        Param("densification_exponent", 3.0, "1", 1.0, 8.0,
              "chosen: stiffening law sigma = E eps (1 + (eps/eps_d)^n) toward densification"),
        Param("bottom_strain", 0.9, "1", 0.5, 0.99,
              "chosen: strain at which the foam is fully densified and the occupant bears on the pan"),
        Param("bottom_stiffness", 2.0e6, "N/m", 1.0e4, 1.0e8,
              "chosen: bottomed-out foam on a rigid pan, ~2 MN/m (stiffer than the 195 kN/m buttock)"),
        Param("damping", 400.0, "N.s/m", 0.0, 1.0e5,
              "chosen: foam damping ratio ~0.2 on the occupant (viscoelastic seat foam, 0.1-0.3)"),
    ),
    "stroking": (
        Param("pan_mass", 12.0, "kg", 2.0, 50.0,
              "chosen: crashworthy rotorcraft seat bucket, 10-20 kg (Desjardins 2006)"),
        Param("limit_load_g", 14.5, "1", 2.0, 40.0,
              "seats-and-pulses.md: 14.5 g is a common helicopter crash-seat value (MIL-S-58095A)"),
        Param("effective_mass", OCCUPANT_SEAT_MASS + 12.0, "kg", 10.0, 200.0,
              "the stroking mass: the M50 occupant model's seat-borne mass plus the bucket"),
        Param("stroke", 0.30, "m", 0.02, 0.60,
              "seats-and-pulses.md: available stroke about 30 cm"),
        Param("ea_stiffness", 2.0e6, "N/m", 1.0e4, 1.0e8,
              "chosen: elastic stiffness of the absorber and rails before it strokes"),
        Param("end_stop_stiffness", 5.0e6, "N/m", 1.0e4, 1.0e9,
              "chosen: steel end-of-stroke stop"),
        Param("end_stop_damping", 2.0e3, "N.s/m", 0.0, 1.0e6, "chosen: end-stop contact damping"),
    ),
    "suspension": (
        Param("pan_mass", 10.0, "kg", 1.0, 50.0,
              "chosen: moving mass of a marine shock-mitigating seat, ~10-15 kg"),
        Param("natural_frequency", 3.0, "Hz", 0.5, 20.0,
              "seats-and-pulses.md: natural frequency 2-5 Hz with the occupant on it"),
        Param("damping_ratio", 0.3, "1", 0.0, 2.0, "chosen: 0.2-0.5 for shock-mitigating seats"),
        Param("sprung_mass", OCCUPANT_SEAT_MASS + 10.0, "kg", 5.0, 200.0,
              "the M50 occupant model's seat-borne mass plus the pan: sets spring and damper"),
        Param("travel", 0.15, "m", 0.02, 0.40,
              "seats-and-pulses.md: travel 10-20 cm, half above and half below the static position"),
        Param("end_stop_stiffness", 1.0e6, "N/m", 1.0e3, 1.0e9,
              "chosen: elastomer bump stops, ~1 MN/m"),
        Param("end_stop_damping", 2.0e3, "N.s/m", 0.0, 1.0e6, "chosen: bump-stop damping"),
    ),
}


def describe(kind: str) -> list[dict]:
    """The parameters of seat ``kind`` with units, ranges and sources."""
    return [p.__dict__ for p in PARAMETERS[check_kind(kind)]]


def check_kind(kind: str) -> str:
    k = str(kind).strip().lower()
    if k not in KINDS:
        raise SeatError(f"unknown seat {kind!r}: accepted {', '.join(KINDS)}")
    return k


def values(kind: str, **overrides) -> dict[str, float]:
    """Parameter values of seat ``kind`` with ``overrides`` checked against their ranges."""
    kind = check_kind(kind)
    params = {p.name: p for p in PARAMETERS[kind]}
    out = {name: p.value for name, p in params.items()}
    for name, v in overrides.items():
        if name not in params:
            raise SeatError(f"seat {kind} has no parameter {name!r}: accepted {', '.join(params)}")
        p = params[name]
        try:
            v = float(v)
        except (TypeError, ValueError):
            raise SeatError(f"seat {kind} parameter {name} = {v!r} is not a number") from None
        if not (math.isfinite(v) and p.low <= v <= p.high):
            u = "" if p.unit == "1" else f" {p.unit}"
            raise SeatError(f"seat {kind} parameter {name} = {v!r}{u} outside the accepted range "
                            f"{p.low:g}-{p.high:g}{u}")
        out[name] = v
    return out


def seat_parameters(kind: str, **overrides) -> np.ndarray:
    """(NSP,) flat parameter array of seat ``kind`` (SI units)."""
    kind = check_kind(kind)
    v = values(kind, **overrides)
    sp = np.zeros(NSP)
    sp[SP_KIND] = KINDS.index(kind)
    sp[SP_MASS] = v["pan_mass"]
    if kind == "cushion":
        sp[SP_THICK] = v["thickness"]
        sp[SP_AREA] = v["area"]
        sp[SP_E] = v["modulus"]
        sp[SP_EPSD] = v["densification_strain"]
        sp[SP_NEXP] = v["densification_exponent"]
        sp[SP_EPSB] = v["bottom_strain"]
        sp[SP_KB] = v["bottom_stiffness"]
        sp[SP_C] = v["damping"]
    elif kind == "stroking":
        sp[SP_K] = v["ea_stiffness"]
        sp[SP_LIMIT] = v["limit_load_g"] * GRAVITY * v["effective_mass"]
        sp[SP_STROKE] = v["stroke"]
        sp[SP_STOP_K] = v["end_stop_stiffness"]
        sp[SP_STOP_C] = v["end_stop_damping"]
    elif kind == "suspension":
        m = v["sprung_mass"]
        w = 2.0 * math.pi * v["natural_frequency"]
        sp[SP_K] = m * w * w
        sp[SP_C] = 2.0 * v["damping_ratio"] * m * w
        static = m * GRAVITY / sp[SP_K]
        # stops half the travel above and below the static position (s = -static at rest)
        sp[SP_LOWER] = -static - 0.5 * v["travel"]
        sp[SP_UPPER] = -static + 0.5 * v["travel"]
        sp[SP_STOP_K] = v["end_stop_stiffness"]
        sp[SP_STOP_C] = v["end_stop_damping"]
    return sp
