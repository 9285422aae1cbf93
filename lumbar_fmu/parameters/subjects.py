"""Subjects M50, F50 and F85 as pure-data parameter sets (Cox).

A subject is a set of scale factors against the M50 model, read from ``subject_scaling.csv``
(Cox, Table 8, female/M50 ratios) and ``subjects.csv``. Model assembly (``model.py``) applies them:

- geometry: sitting height ratio (isotropic scaling of the sagittal geometry);
- body, torso, abdomen and pelvis masses: body-mass ratio; vertebral masses: vertebral volume ratio
  (width^2 x length, L2-L4) and inertias that mass times the geometry ratio squared;
- compression stiffness per joint: the per-level E*A/L ratio (L5/S1 and T11/T12, absent from the
  table, take the ratio of their neighbour L4/L5 and T12/L1);
- shear stiffness per joint: the endplate-area ratio (same neighbour rule);
- bending stiffness: the combined Adams ratio;
- injury risk: the T12/L1 endplate-area ratio scales the force of the M50 Weibull curve (Cox);
- muscles (musculature issue): PCSA ratios and the ischium breadth ratio.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache

from ..errors import InputError
from .anatomy import JOINT_NAMES
from .tables import read_table

SUBJECT_NAMES = ("M50", "F50", "F85")
SUBJECT_CODES = {"M50": 1, "F50": 2, "F85": 3}

_TABLE_LEVELS = {"T12/L1": "T12L1", "L1/L2": "L1L2", "L2/L3": "L2L3", "L3/L4": "L3L4",
                 "L4/L5": "L4L5"}
_NEIGHBOUR = {"L5S1": "L4L5", "T11T12": "T12L1"}


@dataclass(frozen=True)
class Subject:
    """Scale factors of one subject against M50 (dimensionless unless stated)."""

    name: str
    code: int
    description: str
    body_mass: float  # kg
    stature_cm: float
    geometry: float  # sitting height ratio
    mass: float  # body-mass ratio
    vertebral_mass: float
    compression: dict[str, float] = field(default_factory=dict)  # per joint
    endplate: dict[str, float] = field(default_factory=dict)  # per joint
    bending: float = 1.0
    risk_force: float = 1.0  # T12/L1 endplate-area ratio
    pcsa_erector: float = 1.0
    pcsa_rectus: float = 1.0
    ischium_breadth: float = 1.0


def _ratio(rows: tuple, group: str, dimension: str, subject: str) -> float:
    if subject == "M50":
        return 1.0
    for r in rows:
        if r["group"] == group and r["dimension"] == dimension:
            return float(r[f"ratio_{subject}"])
    raise KeyError(f"subject_scaling.csv has no row {group}/{dimension}")


def _per_joint(rows: tuple, group: str, subject: str) -> dict[str, float]:
    vals = {}
    for dim, joint in _TABLE_LEVELS.items():
        vals[joint] = _ratio(rows, group, dim, subject)
    for joint, nb in _NEIGHBOUR.items():
        vals[joint] = vals[nb]
    return {j: vals[j] for j in JOINT_NAMES}


@cache
def _build(name: str) -> Subject:
    rows = read_table("subject_scaling")
    meta = {r["subject"]: r for r in read_table("subjects")}[name]
    stature = {r["dimension"]: r for r in rows if r["group"] == "stature"}["height"]
    length = _ratio(rows, "vertebra", "length (L2-L4)", name)
    width = _ratio(rows, "vertebra", "width (L2-L4)", name)
    body_mass = float(meta["body_mass_kg"])
    m50_mass = float({r["subject"]: r for r in read_table("subjects")}["M50"]["body_mass_kg"])
    return Subject(
        name=name,
        code=int(meta["code"]),
        description=meta["description"],
        body_mass=body_mass,
        stature_cm=float(stature[name]),
        geometry=_ratio(rows, "torso", "sitting height", name),
        mass=body_mass / m50_mass,
        vertebral_mass=width * width * length,
        compression=_per_joint(rows, "compression_stiffness", name),
        endplate=_per_joint(rows, "endplate_area", name),
        bending=_ratio(rows, "bending_stiffness", "combined Adams", name),
        risk_force=_ratio(rows, "endplate_area", "T12/L1", name),
        pcsa_erector=_ratio(rows, "pcsa", "erector spinae (mean)", name),
        pcsa_rectus=_ratio(rows, "pcsa", "rectus abdominis (mean)", name),
        ischium_breadth=_ratio(rows, "pelvis", "max ischium breadth", name),
    )


def get_subject(name: "str | int | Subject") -> Subject:
    """The subject ``name`` (``M50``, ``F50``, ``F85``, or its code 1, 2, 3)."""
    if isinstance(name, Subject):
        return name
    if isinstance(name, (int,)) and not isinstance(name, bool):
        codes = {v: k for k, v in SUBJECT_CODES.items()}
        if name not in codes:
            raise InputError(f"unknown subject code {name!r}: accepted 1 (M50), 2 (F50), 3 (F85)")
        name = codes[name]
    key = str(name).strip().upper()
    if key not in SUBJECT_NAMES:
        raise InputError(f"unknown subject {name!r}: accepted {', '.join(SUBJECT_NAMES)}")
    return _build(key)
