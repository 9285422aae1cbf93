"""The study's sensitivity analysis (Cox, chapter 4): the 28 variables varied jointly over their
+/-1 SD ranges by Latin hypercube sampling, the sub-failure experiment with muscles and IAP, and per
response the Pearson correlation with each variable (95 % confidence interval by Fisher's z) and a
linear metamodel without interactions (least squares on the variables scaled to their ranges).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..analysis.summary import json_text
from ..errors import InputError
from ..experiments.potted import potted_simulation
from ..model.occupant import Occupant
from ..model.study_parameters import model_parameters
from ..parameters.anatomy import CONTRACT_JOINTS
from ..parameters.study_variables import StudyVariable, study_variables
from ..solve.timestep import default_step
from .execution import DEFAULT_CHUNK, execute

#: the study's findings (Cox, chapter 4), checked against the correlations of a run: which
#: variables lead the peak T12/L1 and L5/S1 responses
FINDINGS = {
    "T12L1": {"response": "T12L1.Fz_peak", "expected": ("ComSF", "PCSASF", "IAPinit"),
              "text": "at T12/L1 the peak depends most on axial stiffness, PCSA and initial IAP"},
    "L5S1": {"response": "L5S1.Fz_peak", "expected": ("BendSF", "ShearSF"),
             "text": "at L5/S1 it depends most on bending and shear stiffness"},
    # the study's sentence read literally ("peak IAP ... depends most on axial stiffness, PCSA and
    # initial IAP"): the pressure itself
    "IAP": {"response": "iap_peak", "expected": ("ComSF", "PCSASF", "IAPinit"),
            "text": "peak IAP depends most on axial stiffness, PCSA and initial IAP (literal reading)"},
}


def lhs_samples(n: int, seed: int, variables: tuple[StudyVariable, ...] | None = None) -> np.ndarray:
    """(n, d) Latin hypercube sample of the variables' ranges (scipy.stats.qmc): each variable's
    range is cut into n equal strata and every stratum holds exactly one case."""
    from scipy.stats import qmc

    variables = study_variables() if variables is None else variables
    if not (isinstance(n, (int, np.integer)) and 3 < n <= 1_000_000):
        raise InputError(f"number of cases {n!r} outside the accepted range 4-1000000")
    u = qmc.LatinHypercube(d=len(variables), seed=seed).random(n)
    lo = np.array([v.low for v in variables])
    hi = np.array([v.high for v in variables])
    return qmc.scale(u, lo, hi)


#: the corner of the ranges that bounds the stable step: stiffest joints and tissue, strongest
#: dampers, lightest bodies (the explicit integrator's step is set by the fastest mode)
_STIFF_CORNER = {"ComSF": "high", "BendSF": "high", "ShearSF": "high", "DMPtSF": "high", "DMPrSF": "high",
                 "PassStiffSF": "high", "PCSASF": "high", "IsostressSF": "high", "VmassSF": "low",
                 "InertSF": "low"}


def study_step(experiment: str = "subfailure", subject: str = "M50", activation: str = "relaxed") -> float:
    """One internal step (s) stable for every case of the study: the model's default step rule
    (``timestep.default_step``: within STEP_SAFETY of the critical step, rounded down to a plain
    value) at the stiffest, most damped, lightest corner of the ranges."""
    corner = {v.name: (v.high if _STIFF_CORNER[v.name] == "high" else v.low)
              for v in study_variables() if v.name in _STIFF_CORNER}
    joints, muscles, body = model_parameters(corner)
    occ = Occupant(subject, activation)
    if experiment != "seated":
        return potted_simulation(occ, joints=joints, muscle_params=muscles, body=body).dt
    return default_step(occ.model("seated", joints=joints, muscle_params=muscles, body=body))


def sensitivity_cases(n: int, seed: int, experiment: str = "subfailure", dt: float | None = None,
                      **fixed) -> list[dict]:
    """The study's cases: ``n`` LHS samples of the 28 variables on top of ``fixed`` inputs, all at
    the internal step ``dt`` (default ``study_step``)."""
    variables = study_variables()
    x = lhs_samples(n, seed, variables)
    if dt is None:
        dt = study_step(experiment, fixed.get("subject", "M50"), fixed.get("activation", "relaxed"))
    return [{"case": i, "experiment": experiment, "dt": dt, "dt_checked": True, **fixed,
             **{v.name: float(x[i, k]) for k, v in enumerate(variables)}} for i in range(n)]


def default_responses(experiment: str) -> list[str]:
    """The responses of the study: peak and minimum of each joint's Fz, Fx, My, IAP, torso."""
    joints = [j for j in CONTRACT_JOINTS if experiment == "seated" or j != "T11T12"]
    r = [f"{j}.{k}" for j in joints for k in ("Fz_peak", "Fz_min", "Fx_max", "Fx_min", "My_max", "My_min")]
    r += ["iap_peak", "iap_min"]
    if experiment == "seated":
        r += ["torso_az_peak", "pelvis_az_peak", "DRIz"]
    return r


def pearson_ci(x: np.ndarray, y: np.ndarray, level: float = 0.95) -> tuple[float, float, float]:
    """Pearson r of ``x`` and ``y`` with its confidence interval at ``level`` (Fisher's z:
    atanh r +- z_(1+level)/2 / sqrt(n - 3)). NaN when either is constant."""
    from scipy.stats import norm

    x = np.asarray(x, float)
    y = np.asarray(y, float)
    n = x.size
    sx, sy = np.std(x), np.std(y)
    if n < 4 or sx == 0.0 or sy == 0.0:
        return math.nan, math.nan, math.nan
    r = float(np.mean((x - x.mean()) * (y - y.mean())) / (sx * sy))
    r = max(-1.0, min(1.0, r))
    if abs(r) == 1.0:
        return r, r, r
    z = math.atanh(r)
    half = norm.ppf(0.5 + level / 2.0) / math.sqrt(n - 3)
    return r, math.tanh(z - half), math.tanh(z + half)


def metamodel(x: np.ndarray, y: np.ndarray, names: list[str], lo: np.ndarray, hi: np.ndarray) -> dict:
    """Linear metamodel without interactions, y = b0 + sum b_i u_i with u_i the variable scaled to
    -1..+1 over its range (so b_i is the response change from mid-range to either end), by least
    squares; also the coefficients per unit of each variable and R^2."""
    u = (x - 0.5 * (lo + hi)) / (0.5 * (hi - lo))
    a = np.column_stack([np.ones(len(y)), u])
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    pred = a @ coef
    ss = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - float(np.sum((y - pred) ** 2)) / ss if ss > 0 else math.nan
    per_unit = coef[1:] / (0.5 * (hi - lo))
    n, p = len(y), len(names)
    dof = n - p - 1  # residual degrees of freedom
    out = {"intercept": float(coef[0]), "coef_half_range": dict(zip(names, map(float, coef[1:]))),
           "coef_per_unit": dict(zip(names, map(float, per_unit))), "r2": r2, "n": int(n),
           "predictors": p, "dof": int(dof),
           "r2_adjusted": (1.0 - (1.0 - r2) * (n - 1) / dof) if dof > 0 and math.isfinite(r2) else math.nan}
    if dof <= 0:
        out["caveat"] = (f"{n} cases for {p} variables and an intercept: the fit passes through every case "
                         f"(R^2 = 1 by construction, no residual degrees of freedom); it needs more than "
                         f"{p + 1} cases to mean anything")
    return out


@dataclass
class SensitivityResult:
    table: object  # DataFrame of cases and responses
    variables: tuple
    responses: list
    correlations: dict = field(default_factory=dict)
    metamodels: dict = field(default_factory=dict)
    info: dict = field(default_factory=dict)

    def findings(self, top: int = 3) -> dict:
        """Whether the study's findings reproduce: are the expected variables among the ``top``
        variables by the size of r for the peak T12/L1 and L5/S1 responses?"""
        out = {}
        for key, f in FINDINGS.items():
            resp = f["response"]
            ranked = sorted(((abs(self.correlations[v.name][resp]["r"]), v.name) for v in self.variables
                             if not math.isnan(self.correlations[v.name][resp]["r"])), reverse=True)
            leaders = [name for _, name in ranked[:top]]
            hits = [v for v in f["expected"] if v in leaders]
            out[key] = {"study": f["text"], "response": resp, "leading_variables": leaders,
                        "r": {name: self.correlations[name][resp]["r"] for name in leaders},
                        "expected": list(f["expected"]), "expected_found": hits,
                        "reproduced": len(hits) == len(f["expected"]),
                        "expected_r": {v: self.correlations[v][resp]["r"] for v in f["expected"]}}
        return out

    def to_json(self) -> dict:
        return {"correlations": self.correlations, "metamodel": self.metamodels,
                "findings": self.findings(), **self.info}

    def tornado(self, response: str, path: "str | Path") -> Path:
        from ..analysis.plotting import plot_tornado

        return plot_tornado(self.correlations, response, path, self.info.get("title", ""))


def analyse(table: object, responses: list[str] | None = None, experiment: str = "subfailure") -> SensitivityResult:
    """Correlations and metamodels of ``table`` (cases with the 28 variables and their responses)."""
    variables = study_variables()
    responses = default_responses(experiment) if responses is None else responses
    ok = table[table["status"] == 0] if "status" in table else table
    x = ok[[v.name for v in variables]].to_numpy(float)
    lo = np.array([v.low for v in variables])
    hi = np.array([v.high for v in variables])
    corr: dict = {v.name: {} for v in variables}
    meta: dict = {}
    for resp in responses:
        y = ok[resp].to_numpy(float)
        for k, v in enumerate(variables):
            r, a, b = pearson_ci(x[:, k], y)
            corr[v.name][resp] = {"r": r, "ci": [a, b]}
        if np.std(y) > 0:
            meta[resp] = metamodel(x, y, [v.name for v in variables], lo, hi)
    return SensitivityResult(table, variables, responses, corr, meta,
                             {"cases": int(len(table)), "cases_ok": int(len(ok))})


def sensitivity(n: int = 44, seed: int = 1, *, experiment: str = "subfailure", out: "str | Path" = "sensitivity",
                scheduler: str | None = None, workers: int | None = None, subject: str = "M50",
                activation: str = "relaxed", pulse: str = "halfsine:10g:100ms", plots: bool = True,
                progress: bool = True, chunk: int | None = None) -> SensitivityResult:
    """Run the study: ``n`` LHS cases (``seed``) of ``experiment`` (``subfailure``: the potted
    spine, 3 mm, with muscles and IAP; ``seated``: the occupant on ``pulse``) through
    ``cluster.execute`` into ``out``, then correlations, metamodels and one tornado plot per
    response (``out/tornado/<response>.png``)."""
    fixed = {"subject": subject, "activation": activation, "muscles": True, "iap": True}
    if experiment == "seated":
        fixed["pulse"] = pulse
    elif experiment != "subfailure":
        raise InputError(f"unknown experiment {experiment!r}: accepted subfailure, seated")
    cases = sensitivity_cases(n, seed, experiment, **fixed)
    out = Path(out)
    table, info = execute(cases, out, scheduler=scheduler, workers=workers, progress=progress,
                          chunk=chunk or DEFAULT_CHUNK, meta={"study": f"sensitivity {experiment}", "seed": seed})
    res = analyse(table, experiment=experiment)
    res.info.update({"experiment": experiment, "seed": seed, "subject": subject,
                     "activation": activation, "out": str(out), "run": info,
                     "title": f"{experiment}, {subject} {activation}, {n} LHS cases"})
    if experiment == "seated":
        res.info["pulse"] = pulse
    if plots:
        folder = out / "tornado"
        folder.mkdir(parents=True, exist_ok=True)
        res.info["plots"] = [str(res.tornado(r, folder / f"{r}.png")) for r in res.responses
                             if r in res.metamodels]
    (out / "sensitivity.json").write_text(json_text(res.to_json()), encoding="utf-8")
    return res
