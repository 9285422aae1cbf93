"""The musculature's arrays from data (brief section 4): the strand table (``data/muscle_strands.csv``,
groups and PCSA in ``data/muscle_groups.csv``), the Hill parameters, and the groups' moment arms."""
from __future__ import annotations

import math

import numpy as np

from ..kernels.layout import (
    MP_DAMP, MP_E0, MP_FVML, MP_FVSH, MP_INV_FVSH, MP_INV_PE, MP_INV_SK, MP_KPE, MP_KPE_E0, MP_SK,
    MP_TAU_ACT, MP_TAU_DEACT, MP_U, NG, NMP, NST, ST_BI, ST_BO, ST_F0, ST_GROUP, ST_IX, ST_IZ,
    ST_OX, ST_OZ,
)
from ..parameters import constants as C
from ..parameters.anatomy import BODY_NAMES, GROUPS
from ..parameters.tables import read_table


def group_table() -> dict[str, dict]:
    """Rows of data/muscle_groups.csv keyed by group code."""
    return {r["group"]: r for r in read_table("muscle_groups")}


def muscle_parameters(target: np.ndarray, sk: float = C.FL_SHAPE_SK, fvml: float = C.FV_MAX_LENGTHENING,
                      fvsh: float = C.FV_SHAPE) -> np.ndarray:
    """(NMP,) parameter vector with the 11 target activations ``target``."""
    mus = np.zeros(NMP)
    mus[MP_SK] = sk
    mus[MP_FVML] = fvml
    mus[MP_FVSH] = fvsh
    mus[MP_KPE] = C.FPE_KPE
    mus[MP_E0] = C.FPE_E0
    mus[MP_DAMP] = C.FIBRE_DAMPING
    mus[MP_TAU_ACT] = C.TAU_ACTIVATION
    mus[MP_TAU_DEACT] = C.TAU_DEACTIVATION
    mus[MP_INV_SK] = 1.0 / sk
    mus[MP_INV_FVSH] = 1.0 / fvsh
    mus[MP_KPE_E0] = C.FPE_KPE / C.FPE_E0
    mus[MP_INV_PE] = 1.0 / (math.exp(C.FPE_KPE) - 1.0)
    mus[MP_U:MP_U + NG] = np.asarray(target, dtype=float)
    return mus


def strand_array(subject: "str | int", body_cg: np.ndarray, scale: float, pcsa_sf: float = C.PCSA_SF,
                 isostress_sf: float = C.ISOSTRESS_SF, edotmax: float = C.EDOTMAX,
                 disp_sf: tuple = (1.0, 1.0, 1.0)) -> np.ndarray:
    """(n, NST) strand array for ``subject``; ``body_cg`` (NB, 2) the reference body CGs.

    Attachments scale with the subject's geometry; pelvic attachments widen laterally with the
    ischium breadth ratio (brief section 6); ``disp_sf`` scales the attachment offsets (x, y, z) of
    the sensitivity study (dispSFx/y/z).
    """
    groups = group_table()
    rows = read_table("muscle_strands")
    wsum: dict[str, float] = {}
    for r in rows:  # the group's PCSA is split by the weights, normalised against rounding
        wsum[r["group"]] = wsum.get(r["group"], 0.0) + float(r["weight"])
    out = np.zeros((len(rows), NST))
    sigma = C.SIGMA_MAX * isostress_sf
    for k, r in enumerate(rows):
        g = groups[r["group"]]
        ratio = {"erector": subject.pcsa_erector, "rectus": subject.pcsa_rectus}[g["scaling"]]
        pcsa = float(g["pcsa_cm2"]) * 1e-4 * ratio * pcsa_sf * float(r["weight"]) / wsum[r["group"]]
        bo, bi = BODY_NAMES.index(r["origin_body"]), BODY_NAMES.index(r["insertion_body"])
        o = np.array([float(r["ox"]), float(r["oz"])]) * scale
        i = np.array([float(r["ix"]), float(r["iz"])]) * scale
        yo, yi = float(r["oy"]) * scale, float(r["iy"]) * scale
        if r["origin_body"] == "Sacrum":
            yo *= subject.ischium_breadth
        if r["insertion_body"] == "Sacrum":
            yi *= subject.ischium_breadth
        # offsets from each body's CG, scaled per axis for the sensitivity study
        ro = (o - body_cg[bo]) * np.array([disp_sf[0], disp_sf[2]])
        ri = (i - body_cg[bi]) * np.array([disp_sf[0], disp_sf[2]])
        dy = (yi - yo) * disp_sf[1]
        extra = float(r["extra_length"]) * scale
        l3 = math.sqrt(float(np.sum((body_cg[bi] + ri - body_cg[bo] - ro) ** 2)) + dy * dy)
        l0 = l3 + extra
        vmax = edotmax * C.EDOTMAX_LENGTH_SCALE * l0
        out[k] = (bo, ro[0], ro[1], bi, ri[0], ri[1], dy * dy, extra, 2.0 * pcsa * sigma, 1.0 / l0,
                  1.0 / vmax, GROUPS.index(r["group"]), int(g["abdominal"]))
    return out


def moment_arms(strands: np.ndarray, body_cg: np.ndarray, point: np.ndarray) -> dict[str, float]:
    """Sagittal moment arm (m) of each group about ``point`` (reference posture), F0-weighted,
    positive when the group extends (posterior of the point), over the strands spanning it (whose
    ends lie on either side of the point's height)."""
    num = np.zeros(NG)
    den = np.zeros(NG)
    for s in strands:
        o = body_cg[int(s[ST_BO])] + s[[ST_OX, ST_OZ]]
        i = body_cg[int(s[ST_BI])] + s[[ST_IX, ST_IZ]]
        if not (min(o[1], i[1]) <= point[1] <= max(o[1], i[1])):
            continue
        # moment of a unit pull on the upper end about the point, sign: extension positive
        upper, lower = (i, o) if i[1] > o[1] else (o, i)
        u = (lower - upper) / np.linalg.norm(lower - upper)
        r = upper - point
        m = r[1] * u[0] - r[0] * u[1]  # y-torque of the pull on the upper body (flexion positive)
        g = int(s[ST_GROUP])
        num[g] += -m * s[ST_F0]
        den[g] += s[ST_F0]
    return {GROUPS[g]: float(num[g] / den[g]) for g in range(NG) if den[g] > 0}
