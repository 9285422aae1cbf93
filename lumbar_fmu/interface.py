"""The FMU's variables: names, units, descriptions and ranges (shared/spec/fmu-interface.md).

One table serves the FMU entry script (which registers the variables) and the build's
``modelDescription.xml`` post-processing (which writes units, min/max and descriptions), so the two
cannot drift apart. Pure data: no Numba here.
"""
from __future__ import annotations

from dataclasses import dataclass

from . import constants as C
from .layout import CONTRACT_JOINTS

MUSCLE_GROUPS = ("EXTOBL", "INTOBL", "RECTABD", "THMULT", "LUMULT", "LOPLU", "ILPLU", "LOPTH",
                 "ILPTH", "PSOAS", "QULUM")

#: Unit definitions: name -> SI base-unit exponents.
UNITS = {
    "m/s2": {"m": 1, "s": -2},
    "N": {"kg": 1, "m": 1, "s": -2},
    "N.m": {"kg": 1, "m": 2, "s": -2},
    "Pa": {"kg": 1, "m": -1, "s": -2},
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


@dataclass(frozen=True)
class Variable:
    name: str
    type: str  # Real, Integer, Boolean
    causality: str  # input, parameter, output
    variability: str  # continuous, fixed, discrete
    description: str
    unit: str | None = None
    start: float | int | bool | None = None
    min: float | None = None
    max: float | None = None


_G = C.MAX_SEAT_ACCELERATION


def lumbar_spine_variables() -> list[Variable]:
    """Every variable of LumbarSpine.fmu, in value-reference order."""
    v = [
        Variable("seat.az", "Real", "input", "continuous",
                 "seat-pan vertical acceleration, kinematic (0 at rest, unless accelerometer_input), "
                 f"positive up; accepted |a| <= {_G:.0f} m/s2 (500 g)", "m/s2", 0.0, -_G, _G),
        Variable("seat.ax", "Real", "input", "continuous",
                 "seat-pan fore-aft acceleration, positive forward (0 if unused)", "m/s2", 0.0, -_G, _G),
        Variable("subject", "Integer", "parameter", "fixed", "subject: 1 = M50, 2 = F50, 3 = F85",
                 None, 1, 1, 3),
        Variable("activation", "Integer", "parameter", "fixed",
                 "muscle activation: 0 = no active muscle, 1 = relaxed, 2 = tensed, 3 = custom (act.*)",
                 None, 1, 0, 3),
    ]
    for g in MUSCLE_GROUPS:
        v.append(Variable(f"act.{g}", "Real", "parameter", "fixed",
                          f"custom activation of muscle group {g} (activation = 3), 0 to 1", "1", 0.0,
                          0.0, 1.0))
    v += [
        Variable("muscles", "Boolean", "parameter", "fixed",
                 "active and passive musculature on (off: the bare osteoligamentous spine)", None, True),
        Variable("iap", "Boolean", "parameter", "fixed", "intra-abdominal pressure on", None, True),
        Variable("accelerometer_input", "Boolean", "parameter", "fixed",
                 "inputs include gravity (+1 g at rest), as an accelerometer reads", None, False),
        Variable("gravity", "Real", "parameter", "fixed", "gravitational acceleration", "m/s2",
                 C.GRAVITY, 0.0, 30.0),
    ]
    for j in CONTRACT_JOINTS:
        v += [
            Variable(f"{j}.Fz", "Real", "output", "continuous",
                     f"{j} axial force in the lower body's joint frame, compression positive", "N"),
            Variable(f"{j}.Fx", "Real", "output", "continuous",
                     f"{j} anteroposterior shear, anterior positive", "N"),
            Variable(f"{j}.My", "Real", "output", "continuous", f"{j} flexion moment, flexion positive",
                     "N.m"),
        ]
    v += [
        Variable("T12L1.Fz_peak", "Real", "output", "continuous",
                 "running maximum of T12L1.Fz since t = 0", "N"),
        Variable("risk.T12L1", "Real", "output", "continuous",
                 "Weibull T12/L1 fracture probability at T12L1.Fz_peak, for the chosen subject", "1"),
        Variable("DRIz", "Real", "output", "continuous",
                 "Dynamic Response Index of the seat input so far (18: ~5 % risk; AEP-55 limit 17.7)", "1"),
        Variable("lumbar_load_peak", "Real", "output", "continuous",
                 "running maximum pelvis-lumbar compression (L5S1), 14 CFR 25.562 limit 6672 N", "N"),
        Variable("iap.p", "Real", "output", "continuous",
                 "intra-abdominal pressure (gauge; 0 when iap is off)", "Pa"),
        Variable("seat.Fz", "Real", "output", "continuous",
                 "force the occupant exerts on the seat pan, positive down (for coupling)", "N"),
        Variable("torso.az", "Real", "output", "continuous", "upper torso vertical acceleration",
                 "m/s2"),
        Variable("pelvis.az", "Real", "output", "continuous", "pelvis vertical acceleration", "m/s2"),
    ]
    for g in MUSCLE_GROUPS:
        v.append(Variable(f"muscle.{g}", "Real", "output", "continuous",
                          f"tension of muscle group {g}, both sides (0 without muscles)", "N"))
    v += [
        Variable("valid", "Boolean", "output", "discrete",
                 "true while every joint stays inside its law's valid compression range"),
    ]
    return v
