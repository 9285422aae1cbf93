"""Full-activation injury risk from convulsive therapy (Cox, chapter 6): a Weibayes analysis.

Weibayes is the Weibull maximum-likelihood estimate of the scale when the shape is known: for
failure loads t_i (r of them) and suspensions s_j (loads survived),

    eta = ( (sum t_i^beta + sum s_j^beta) / r )^(1/beta),

with the two-sided confidence interval from 2 sum t^beta / eta^beta ~ chi-square(2 r).

The analysis: patients in convulsive therapy without muscle relaxant (``tetanus_studies.csv``)
loaded their spines by full muscle tetanus; each fractured patient is a failure and each intact one
a suspension at the tetanic T12/L1 force of that population. The force is this model's: the
subject (M50, F50: present-day anthropometry) lying supine (no gravity along the spine, sacrum
held) with all eleven groups fully active, scaled to the patients' era by the PCSA ratio of
``demographics_1939_2014.csv`` (muscle force is proportional to PCSA). The shape is the M50 curve's
(``risk_weibull.csv``). The 1945 scale is then carried to 2010 by the vertebral endplate-area ratio
(strength is proportional to area), taken from body mass by geometric similarity (area ~ mass^(2/3)).
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..analysis.load_paths import PATH_COLUMNS
from ..kernels.layout import J_T12L1, OUT_FZ, OUT_IAP, OUT_MUSCLE, ST_F0, ST_GROUP
from ..model.muscles import group_table
from ..model.occupant import Occupant
from ..parameters import constants as C
from ..parameters.anatomy import GROUPS
from ..parameters.study_variables import study_variables
from ..parameters.tables import read_table
from ..solve.simulation import Simulation

#: the endplate-area scaling between eras: area ~ (body mass)^AREA_MASS_EXPONENT. *Chosen*: geometric
#: similarity (Schmidt-Nielsen 1984, Scaling: why is animal size so important?): areas scale with
#: length^2 and mass with length^3.
AREA_MASS_EXPONENT = 2.0 / 3.0
#: the PCSA rows of demographics_1939_2014.csv averaged into one era ratio per sex
PCSA_ROWS = ("PCSA right erector spinae", "PCSA left erector spinae", "PCSA right rectus abdominis",
             "PCSA left rectus abdominis", "PCSA right internal oblique", "PCSA left quadratus lumborum")


def weibayes(failures: np.ndarray, suspensions: np.ndarray = (), shape: float = C.RISK_SHAPE_M50,
             level: float = 0.95) -> tuple[float, float, float]:
    """Weibayes scale (same units as the loads) with its two-sided confidence interval at ``level``."""
    from scipy.stats import chi2

    t = np.asarray(failures, float)
    s = np.asarray(suspensions, float)
    r = t.size
    if r == 0:
        raise InputError("Weibayes needs at least one failure (with none it gives only a lower bound)")
    if not (math.isfinite(shape) and shape > 0):
        raise InputError(f"Weibull shape {shape!r} must be positive")
    if np.any(t <= 0) or np.any(s <= 0) or not (np.all(np.isfinite(t)) and np.all(np.isfinite(s))):
        raise InputError("failure and suspension loads must be positive and finite")
    total = float(np.sum(t ** shape) + np.sum(s ** shape))
    eta = (total / r) ** (1.0 / shape)
    a = 1.0 - level
    lo = (2.0 * total / chi2.ppf(1.0 - a / 2.0, 2 * r)) ** (1.0 / shape)
    hi = (2.0 * total / chi2.ppf(a / 2.0, 2 * r)) ** (1.0 / shape)
    return eta, lo, hi


def weibayes_grouped(force: float, n: int, r: int, shape: float = C.RISK_SHAPE_M50,
                     level: float = 0.95) -> tuple[float, float, float]:
    """Weibayes for ``r`` failures and ``n - r`` suspensions all at one ``force``:
    eta = force (n / r)^(1/beta)."""
    if not (0 < r <= n):
        raise InputError(f"need 0 < failures <= cases, got {r} of {n}")
    return weibayes(np.full(r, force), np.full(n - r, force), shape, level)


def quantal_scale(force: float, n: int, r: int, shape: float = C.RISK_SHAPE_M50) -> float:
    """The binomial maximum-likelihood scale when everyone saw ``force`` and ``r`` of ``n`` broke:
    1 - exp(-(F/eta)^beta) = r/n (Weibayes counts the failures as if they broke just at F)."""
    return force / (-math.log(1.0 - r / n)) ** (1.0 / shape)


def incidence() -> dict:
    """Patients and fractured patients by sex, pooled over the studies that report both."""
    out = {"male": [0, 0], "female": [0, 0], "lumbar_fractures": 0, "patients": 0, "fractured": 0}
    for row in read_table("tetanus_studies"):
        out["patients"] += int(row["n"])
        out["fractured"] += int(row["fx"])
        if row["L"]:
            out["lumbar_fractures"] += int(row["L"])
        for sex, n_col, fx_col in (("male", "m", "m_fx"), ("female", "f", "f_fx")):
            if row[n_col] and row[fx_col]:
                out[sex][0] += int(row[n_col])
                out[sex][1] += int(row[fx_col])
    return {"male": {"n": out["male"][0], "fractured": out["male"][1]},
            "female": {"n": out["female"][0], "fractured": out["female"][1]},
            "all": {"n": out["patients"], "fractured": out["fractured"],
                    "lumbar_fractures": out["lumbar_fractures"]}}


def era_ratios() -> dict:
    """Per sex: the 1939/2014 PCSA ratio (mean of the PCSA rows) and the 2014/1939 body-mass ratio."""
    rows = {r["quantity"]: r for r in read_table("demographics_1939_2014")}
    out = {}
    for sex, key in (("male", "M50"), ("female", "F50")):
        pcsa = [float(rows[q][f"{key}_1939"]) / float(rows[q][f"{key}_2014"]) for q in PCSA_ROWS]
        mass = float(rows["weight"][f"{key}_2014"]) / float(rows["weight"][f"{key}_1939"])
        out[sex] = {"pcsa_1939_over_2014": float(np.mean(pcsa)), "mass_2014_over_1939": mass,
                    "area_2014_over_1939": mass ** AREA_MASS_EXPONENT}
    return out


def _tetanus(subject: str) -> Simulation:
    """``subject`` supine (no gravity along the spine, sacrum held), all eleven groups fully active,
    at its static equilibrium."""
    return Simulation(Occupant(subject, list(np.ones(11))).model("standing", gravity=0.0))


def tetanic_force(subject: str) -> float:
    """T12/L1 compression (N) of ``subject`` under full tetanus of all eleven groups, supine."""
    return float(_tetanus(subject).static_out[OUT_FZ + J_T12L1])


def tetanus_strength(subject: str) -> dict:
    """What the tetanic T12/L1 force is made of: per group its PCSA (cm2 per side, the subject's),
    maximal force F0 = PCSA sigma_max (both sides), tension at tetanus, and the PCSA's source
    (``data/muscle_groups.csv``); and the load paths across T12/L1 at tetanus (N, compression
    positive: the strands' pull, and what the IAP and the passive tissue take off the joint)."""
    sim = _tetanus(subject)
    m, out = sim.model, sim.static_out
    rows = group_table()
    groups = {}
    for i, g in enumerate(GROUPS):
        f0 = float(np.sum(m.strands[m.strands[:, ST_GROUP] == i, ST_F0]))
        groups[g] = {"pcsa_cm2_per_side": f0 / (2.0 * C.SIGMA_MAX) * 1e4, "F0_N": f0,
                     "tetanus_N": float(out[OUT_MUSCLE + i]), "source": rows[g]["pcsa_source"]}
    paths = {p: float(out[c + J_T12L1]) for p, c in PATH_COLUMNS.items()}
    return {"subject": subject, "groups": groups, "sum_F0_N": sum(g["F0_N"] for g in groups.values()),
            "T12L1_paths_N": paths, "iap_Pa": float(out[OUT_IAP])}


def analysis(shape: float = C.RISK_SHAPE_M50) -> dict:
    """The Weibayes curves per sex and era, beside ``risk_weibull.csv``."""
    inc = incidence()
    ratios = era_ratios()
    table = {r["curve"]: r for r in read_table("risk_weibull")}
    curves = {}
    for sex, subject in (("male", "M50"), ("female", "F50")):
        f_2014 = tetanic_force(subject)
        f_1945 = f_2014 * ratios[sex]["pcsa_1939_over_2014"]
        n, r = inc[sex]["n"], inc[sex]["fractured"]
        eta, lo, hi = weibayes_grouped(f_1945, n, r, shape)
        area = ratios[sex]["area_2014_over_1939"]
        for era, scale, ci in ((1945, eta, (lo, hi)), (2010, eta * area, (lo * area, hi * area))):
            name = f"{sex}_{era}"
            study = float(table[name]["scale_N"])
            curves[name] = {"shape": shape, "scale_N": scale, "ci95_N": list(ci),
                            "quantal_mle_scale_N": quantal_scale(f_1945, n, r, shape) * (area if era == 2010 else 1.0),
                            "force_at_50pct_N": scale * math.log(2.0) ** (1.0 / shape),
                            "study_scale_N": study, "study_scale_sd_N": float(table[name]["scale_sd_N"]),
                            "difference_pct": 100.0 * (scale / study - 1.0)}
        curves[f"{sex}_1945"]["tetanic_T12L1_N"] = f_1945
        curves[f"{sex}_2010"]["tetanic_T12L1_N"] = f_2014
        for era in (1945, 2010):
            c = curves[f"{sex}_{era}"]
            # the scale is proportional to the tetanic force (the shape fixed): the force the study's
            # scale implies, and the PCSA factor that would give it (every strand scales with PCSA)
            c["implied_tetanic_T12L1_N"] = c["tetanic_T12L1_N"] * c["study_scale_N"] / c["scale_N"]
            c["pcsa_factor_needed"] = c["study_scale_N"] / c["scale_N"]
    pcsa = next(v for v in study_variables() if v.name == "PCSASF")
    return {"incidence": inc, "era_ratios": ratios, "shape": shape, "curves": curves,
            "strength": {s: tetanus_strength(s) for s in ("M50", "F50")},
            "pcsa_sf_range": [pcsa.low, pcsa.high],
            "method": "Weibayes, fixed M50 shape; failures and suspensions at the tetanic T12/L1 force "
                      "of this model (supine, all groups fully active), PCSA-scaled to 1939; 2010 by the "
                      "endplate-area ratio (body mass^(2/3))"}
