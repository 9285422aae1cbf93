"""The sensitivity study's 28 variables (Cox, chapter 4; ``data/sensitivity_ranges.csv``).

Every variable's value is an absolute value in the table's units (a CG position in m, a scale
factor, a stress in Pa). ``model.study_parameters`` turns a set of values into the model's
parameter sets; the table's nominal values are this model's defaults.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

from .tables import read_table


@dataclass(frozen=True)
class StudyVariable:
    name: str
    category: str
    description: str
    nominal: float
    low: float
    high: float
    source: str


@cache
def study_variables() -> tuple[StudyVariable, ...]:
    """The 28 variables with their nominal values and +/-1 SD ranges."""
    return tuple(StudyVariable(r["variable"], r["category"], r["description"], float(r["nominal"]),
                               float(r["min"]), float(r["max"]), r["source"])
                 for r in read_table("sensitivity_ranges"))
