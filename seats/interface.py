"""Variables of the seat FMUs (shared/spec/fmu-interface.md, "Seat FMUs"): one table per seat kind,
read by the FMU (registration) and by the build (units, ranges, descriptions). Pure data.

Ports: ``floor.az`` and ``occupant.Fz`` in; ``seat.az`` (to LumbarSpine's ``seat.az``),
``seat.vz``, ``seat.z`` out. Every seat parameter of ``parameters.py`` is an FMU parameter with
its range; the stroking seat adds ``stroke_used`` and ``energy_absorbed``, every seat but the rigid one
``bottomed``.
"""
from __future__ import annotations

from lumbar_fmu import constants as C
from lumbar_fmu.interface import Variable

from .parameters import GRAVITY, OCCUPANT_SEAT_MASS, PARAMETERS, check_kind

#: modelIdentifier (entry-script class name) of each seat FMU
MODEL_IDENTIFIERS = {"rigid": "SeatRigid", "cushion": "SeatCushion", "stroking": "SeatStroking",
                     "suspension": "SeatSuspension"}
_G = C.MAX_SEAT_ACCELERATION
#: largest occupant force accepted on the pan (N): 100 times the M50 weight
MAX_OCCUPANT_FORCE = 100.0 * OCCUPANT_SEAT_MASS * GRAVITY
#: default of occupant_static_load: the static seat force of LumbarSpine's M50 occupant (N), its
#: total mass times g; the seat starts at static equilibrium under it
OCCUPANT_STATIC_FZ = round(OCCUPANT_SEAT_MASS * GRAVITY, 3)


def seat_variables(kind: str) -> list[Variable]:
    """Every variable of the seat FMU of ``kind``, in value-reference order."""
    kind = check_kind(kind)
    v = [
        Variable("floor.az", "Real", "input", "continuous",
                 f"floor/vehicle vertical acceleration, kinematic (0 at rest), positive up; accepted "
                 f"|a| <= {_G:.0f} m/s2 (500 g)", "m/s2", 0.0, -_G, _G),
        Variable("occupant.Fz", "Real", "input", "continuous",
                 "occupant force on the seat pan, positive down (from LumbarSpine seat.Fz)", "N",
                 OCCUPANT_STATIC_FZ, -MAX_OCCUPANT_FORCE, MAX_OCCUPANT_FORCE),
    ]
    for p in PARAMETERS[kind]:
        v.append(Variable(p.name, "Real", "parameter", "fixed", f"{p.name.replace('_', ' ')}: {p.source}",
                          p.unit, p.value, p.low, p.high))
    v += [
        Variable("occupant_static_load", "Real", "parameter", "fixed",
                 "the occupant's static force on the pan, under which the seat starts at rest: "
                 "LumbarSpine's static seat.Fz (M50 474.4 N, F50 408.7 N, F85 473.4 N)", "N",
                 OCCUPANT_STATIC_FZ, 0.0, MAX_OCCUPANT_FORCE),
        Variable("payload_mass", "Real", "parameter", "fixed",
                 "rigid mass moving with the pan, for the seat alone (0 when an occupant FMU is "
                 "coupled)", "kg", 0.0, 0.0, 500.0),
        Variable("gravity", "Real", "parameter", "fixed", "gravitational acceleration", "m/s2",
                 GRAVITY, 0.0, 30.0),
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
    return v
