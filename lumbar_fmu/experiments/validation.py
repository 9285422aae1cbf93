"""The model against the study's reported values (brief section 9): each case names the model's
value, the study's, a tolerance with its rationale, and whether it passes. These are validation
bands, not the regression net (the golden results pin what the model achieves)."""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..parameters import constants as C
from .potted import sacral_displacement


@dataclass(frozen=True)
class ValidationCase:
    """One comparison with the study: the model's value comes from ``model()``."""

    name: str
    reference: float
    unit: str
    tolerance: float  # relative, or absolute when ``absolute``
    rationale: str
    source: str
    model: Callable[[dict], float]
    absolute: bool = False

    def check(self, runs: dict) -> dict:
        """The row: model value, reference, tolerance and pass."""
        value = float(self.model(runs))
        err = abs(value - self.reference) if self.absolute else abs(value / self.reference - 1.0)
        return {"name": self.name, "model": value, "reference": self.reference, "unit": self.unit,
                "tolerance": self.tolerance, "relative": not self.absolute, "pass": bool(err <= self.tolerance),
                "rationale": self.rationale, "source": self.source}


CASES = (
    ValidationCase("sub-failure T12/L1 peak (D = 3 mm)", C.TARGET_SUBFAILURE_PEAK, "N", 0.10,
                   "the study's calibration tolerance for its own model", "brief section 9 (seed ch. 5)",
                   lambda r: r["subfailure"].t12l1_peak),
    ValidationCase("sub-failure T12/L1 peak time", 0.012, "s", 0.002,
                   "'peaking near 12 ms' of a 24 ms sin^2 pulse: within 2 ms", "brief section 9",
                   lambda r: r["subfailure"].t_fz[5], absolute=True),
    ValidationCase("failure T12/L1 peak", C.TARGET_FAILURE_PEAK, "N", 0.10,
                   "the study's calibration tolerance", "brief section 9 (seed ch. 5)",
                   lambda r: r["failure"].t12l1_peak),
    ValidationCase("failure strain energy at the peak", C.TARGET_FAILURE_ENERGY, "J", 0.15,
                   "the brief's +/-15 % band of the energy-force curve at 4809 N", "brief section 9",
                   lambda r: r["failure"].energy_at_peak),
    ValidationCase("failure T12/L1 risk", C.TARGET_FAILURE_RISK, "1", 0.05,
                   "the risk of the study's failure load; the force band maps to about +/-0.05",
                   "brief section 9", lambda r: r["failure"].risk, absolute=True),
)


def validate(cases: tuple[ValidationCase, ...] = CASES) -> list[dict]:
    """Run the experiments the cases need and return one row per case."""
    runs = {"subfailure": sacral_displacement("subfailure"), "failure": sacral_displacement("failure")}
    return [c.check(runs) for c in cases]
