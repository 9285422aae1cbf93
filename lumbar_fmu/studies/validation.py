"""The model against the study (``lumbar-fmu validate``): every experiment of the study that the
model re-creates, each case with the model's value, the study's, a tolerance with its rationale, and
pass or fail. These are validation bands, not the regression net (the golden results pin what the
model achieves); a miss is reported, never tuned away.

The runs the cases read are made once per call (``RUNS``): the potted spine (bare sub-failure and
failure; the full model relaxed, tensed and F85 from its gravity preload), the Weibayes analysis,
the 44-case sensitivity study, and the DRIz oscillator under a long step.
"""
from __future__ import annotations

import math
import tempfile
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..analysis.risk import driz_from_peak
from ..errors import MissingExtraError, require
from ..experiments.potted import sacral_displacement
from ..experiments.weibayes import analysis as weibayes_analysis
from ..kernels.layout import J_L5S1, J_T12L1, NOUT, OUT_DRI_X, TR_DRI_XMAX
from ..model.assembly import build_model
from ..parameters import constants as C
from ..parameters.tables import read_table
from ..solve.simulation import Simulation
from .sensitivity import sensitivity

#: the step of A g that rings the DRIz oscillator out (g, s)
DRI_STEP_G, DRI_STEP_S = 10.0, 0.5


def _sensitivity(progress: bool) -> object:
    with tempfile.TemporaryDirectory(prefix="lumbar_fmu_validate_") as tmp:
        # 44 cases take under a second in this process: a cluster would cost more to start
        return sensitivity(44, 1, out=tmp, plots=False, progress=progress, scheduler="serial")


def _dri_closed_form() -> float:
    """DRIz of a long step of DRI_STEP_G g: (1 + exp(-zeta pi / sqrt(1 - zeta^2))) A."""
    z = C.DRI_ZETA
    return (1.0 + math.exp(-z * math.pi / math.sqrt(1.0 - z * z))) * DRI_STEP_G


def _driz_step(progress: bool) -> dict:
    """DRIz of the integrator's oscillator under a long step of DRI_STEP_G g, its history and the
    closed form."""
    sim = Simulation(build_model("M50", "seated"))
    n = int(round(DRI_STEP_S / sim.dt))
    ain = np.zeros((n + 1, 2))
    ain[1:, 0] = DRI_STEP_G * C.GRAVITY
    rec = np.zeros((n, NOUT))
    sim.advance(ain, rec=rec)
    return {"model": driz_from_peak(float(sim.track[TR_DRI_XMAX])), "closed_form": _dri_closed_form(),
            "time": np.arange(1, n + 1) * sim.dt, "dri": rec[:, OUT_DRI_X] * C.DRI_OMEGA ** 2 / C.GRAVITY}


#: run name -> how to make it (``progress`` on for long ones)
RUNS: dict[str, Callable[[bool], object]] = {
    "subfailure": lambda p: sacral_displacement("subfailure"),
    "failure": lambda p: sacral_displacement("failure"),
    "relaxed": lambda p: sacral_displacement("subfailure", activation="relaxed"),
    "tensed": lambda p: sacral_displacement("subfailure", activation="tensed"),
    "F85": lambda p: sacral_displacement("subfailure", subject="F85", activation="relaxed"),
    "weibayes": lambda p: weibayes_analysis(),
    "sensitivity": _sensitivity,
    "driz": _driz_step,
}


@dataclass(frozen=True)
class ValidationCase:
    """One comparison with the study: the model's value comes from ``model(runs)``."""

    name: str
    experiment: str
    reference: float
    unit: str
    tolerance: float  # relative, or absolute when ``absolute``
    rationale: str
    source: str
    needs: tuple[str, ...]
    model: Callable[[dict], float]
    absolute: bool = False

    def check(self, runs: dict) -> dict:
        """The row: model value, reference, tolerance and pass."""
        value = float(self.model(runs))
        err = abs(value - self.reference) if self.absolute else abs(value / self.reference - 1.0)
        return {"name": self.name, "experiment": self.experiment, "model": value, "reference": self.reference,
                "unit": self.unit, "tolerance": self.tolerance, "relative": not self.absolute,
                "pass": bool(err <= self.tolerance), "rationale": self.rationale, "source": self.source}


_PRED = ("a prediction of the whole model, not a calibration: within 25 % counts as reproduced "
         "(the study's own band for its predictions is not given)")
_COX_53 = "Cox, chapter 5.3.2"


def _finding(key: str) -> Callable[[dict], float]:
    return lambda r: len(r["sensitivity"].findings()[key]["expected_found"])


def _weibayes(curve: str) -> ValidationCase:
    table = {r["curve"]: r for r in read_table("risk_weibull")}
    row, sd = float(table[curve]["scale_N"]), float(table[curve]["scale_sd_N"])
    return ValidationCase(f"Weibayes scale {curve}", "weibayes", row, "N", round(2.0 * sd / row, 3),
                          "two of the study's standard deviations of the scale", "risk_weibull.csv (Cox, Table 15)",
                          ("weibayes",), lambda r: r["weibayes"]["curves"][curve]["scale_N"])


CASES: tuple[ValidationCase, ...] = (
    ValidationCase("sub-failure T12/L1 peak (D = 3 mm)", "potted bare", C.TARGET_SUBFAILURE_PEAK, "N", 0.10,
                   "the study's calibration tolerance for its own model", "Cox, chapter 5",
                   ("subfailure",), lambda r: r["subfailure"].t12l1_peak),
    ValidationCase("sub-failure T12/L1 peak time", "potted bare", 0.012, "s", 0.002,
                   "'peaking near 12 ms' of a 24 ms sin^2 pulse: within 2 ms", "Cox, chapter 5",
                   ("subfailure",), lambda r: r["subfailure"].t_fz[J_T12L1], absolute=True),
    ValidationCase("sub-failure per-level trend: L5/S1 over T12/L1 peak", "potted bare",
                   C.STUDY_SUBFAILURE_LEVEL_RANGE[1] / C.STUDY_SUBFAILURE_LEVEL_RANGE[0], "1", 0.15,
                   "'about 930-1200 N', rising from T12/L1 to L5/S1: the ratio within 15 %", "Cox, chapter 5",
                   ("subfailure",), lambda r: r["subfailure"].peak_fz[J_L5S1] / r["subfailure"].t12l1_peak),
    ValidationCase("failure T12/L1 peak", "potted bare", C.TARGET_FAILURE_PEAK, "N", 0.10,
                   "the study's calibration tolerance", "Cox, chapter 5",
                   ("failure",), lambda r: r["failure"].t12l1_peak),
    ValidationCase("failure strain energy at the peak", "potted bare", C.TARGET_FAILURE_ENERGY, "J", 0.15,
                   "the study's +/-15 % band of the energy-force curve at 4809 N", "Cox, chapter 5",
                   ("failure",), lambda r: r["failure"].energy_at_peak),
    ValidationCase("failure T12/L1 risk", "potted bare", C.TARGET_FAILURE_RISK, "1", 0.05,
                   "the risk of the study's failure load; the force band maps to about +/-0.05",
                   "Cox, chapter 5", ("failure",), lambda r: r["failure"].risk, absolute=True),
    ValidationCase("whole model sub-failure T12/L1 peak, M50 relaxed", "potted full", C.STUDY_SUBFAILURE_RELAXED,
                   "N", 0.25, _PRED, _COX_53, ("relaxed",), lambda r: r["relaxed"].t12l1_peak),
    ValidationCase("whole model sub-failure T12/L1 peak, M50 tensed", "potted full", C.STUDY_SUBFAILURE_TENSED,
                   "N", 0.25, _PRED, _COX_53, ("tensed",), lambda r: r["tensed"].t12l1_peak),
    ValidationCase("whole model sub-failure T12/L1 peak, F85 relaxed", "potted full",
                   C.STUDY_SUBFAILURE_F85_RELAXED, "N", 0.25, _PRED, _COX_53, ("F85",),
                   lambda r: r["F85"].t12l1_peak),
    ValidationCase("tensed over relaxed T12/L1 peak, M50", "potted full",
                   C.STUDY_SUBFAILURE_TENSED / C.STUDY_SUBFAILURE_RELAXED, "1", 0.25, _PRED, _COX_53,
                   ("relaxed", "tensed"), lambda r: r["tensed"].t12l1_peak / r["relaxed"].t12l1_peak),
    ValidationCase("F85 over M50 relaxed T12/L1 peak", "potted full",
                   C.STUDY_SUBFAILURE_F85_RELAXED / C.STUDY_SUBFAILURE_M50_RELAXED_VS_F85, "1", 0.25, _PRED,
                   _COX_53, ("relaxed", "F85"), lambda r: r["F85"].t12l1_peak / r["relaxed"].t12l1_peak),
    ValidationCase("gravity alone, tensed: T12/L1 compression standing", "gravity tensed",
                   C.STUDY_GRAVITY_TENSED_T12L1, "N", 0.10,
                   "a static state the optimisation sets up (Cox, chapter 3): within 10 %",
                   "Cox, chapter 7", ("tensed",), lambda r: r["tensed"].fz[0, J_T12L1]),
    ValidationCase("sensitivity: T12/L1 peak led by ComSF, PCSASF, IAPinit", "sensitivity", 3.0, "variables",
                   1.0, "how many of the three named variables rank in the top three by |r| (44 LHS cases: "
                   "|r| is uncertain by about +/-0.3, so one swap is allowed)", "Cox, chapter 4",
                   ("sensitivity",), _finding("T12L1"), absolute=True),
    ValidationCase("sensitivity: L5/S1 peak led by BendSF, ShearSF", "sensitivity", 2.0, "variables", 1.0,
                   "how many of the two named variables rank in the top three by |r|; one may be missed",
                   "Cox, chapter 4", ("sensitivity",), _finding("L5S1"), absolute=True),
    *(_weibayes(c) for c in ("male_1945", "male_2010", "female_1945", "female_2010")),
    ValidationCase(f"DRIz of a {DRI_STEP_G:g} g step against its closed form", "DRIz", _dri_closed_form(), "1",
                   0.005, "(1 + exp(-zeta pi / sqrt(1 - zeta^2))) A for a step of A g, the reference; the "
                   "integrator's second-order oscillator within 0.5 %", "Cox", ("driz",),
                   lambda r: r["driz"]["model"]),
)
#: the cases CI runs (``lumbar-fmu validate --quick``): all but the 44-case sensitivity study
QUICK = tuple(c.name for c in CASES if "sensitivity" not in c.needs)


def make_runs(cases: tuple[ValidationCase, ...], progress: bool = False) -> dict:
    """The runs ``cases`` need, each made once."""
    names = sorted({n for c in cases for n in c.needs}, key=list(RUNS).index)
    return {n: RUNS[n](progress) for n in names}


def validate(cases: tuple[ValidationCase, ...] = CASES, runs: dict | None = None,
             progress: bool = False) -> list[dict]:
    """One row per case (``ValidationCase.check``), running what the cases need unless ``runs``
    holds it."""
    runs = dict(runs or {})
    missing = tuple(c for c in cases if any(n not in runs for n in c.needs))
    runs.update(make_runs(missing, progress))
    return [c.check(runs) for c in cases]


def select(names: "list[str] | tuple[str, ...] | None" = None, quick: bool = False) -> tuple[ValidationCase, ...]:
    """The cases named (all by default; ``quick``: ``QUICK``)."""
    wanted = QUICK if quick else names
    if wanted is None:
        return CASES
    return tuple(c for c in CASES if c.name in wanted)


def run_validation(out: "str | None" = None, quick: bool = False, progress: bool = True) -> dict:
    """``lumbar-fmu validate``: every case (``quick``: ``QUICK``), the report written into ``out``
    when given. Returns ``{"cases": rows, "report": path or None, "wall_s"}``; a failing case is a
    result, not an error."""
    import sys
    import time

    from .validation_report import write_report

    t0 = time.perf_counter()
    cases = select(quick=quick)
    names = sorted({n for c in cases for n in c.needs}, key=list(RUNS).index)
    if "sensitivity" in names:  # before anything runs
        try:
            require("pandas", "studies")
        except MissingExtraError as exc:
            raise MissingExtraError(f"the sensitivity study of the full report: {exc}; or run "
                                    "lumbar-fmu validate --quick, which leaves it out") from None
    runs = {}
    for k, n in enumerate(names):
        if progress:
            print(f"validate: run {k + 1}/{len(names)}: {n} ...", file=sys.stderr, flush=True)
        runs[n] = RUNS[n](progress)
    rows = validate(cases, runs)
    wall = time.perf_counter() - t0
    report = str(write_report(rows, runs, out, wall)) if out else None
    return {"cases": rows, "report": report, "wall_s": wall}
