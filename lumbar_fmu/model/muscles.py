"""The musculature's arrays from data (Cox): the strand table (``data/muscle_strands.csv``,
groups and PCSA in ``data/muscle_groups.csv``), the Hill parameters, and the groups' moment arms."""
from __future__ import annotations

import math
from functools import cache

import numpy as np

from ..kernels.layout import (
    MP_DAMP, MP_E0, MP_FVML, MP_FVSH, MP_INV_FVSH, MP_INV_PE, MP_INV_SK, MP_KPE, MP_KPE_E0, MP_SK,
    MP_TAU_ACT, MP_TAU_DEACT, MP_U, NG, NMP, NST, ST_ABD, ST_BI, ST_BO, ST_DY2, ST_EXTRA, ST_F0, ST_GROUP,
    ST_INV_L0, ST_INV_VMAX, ST_IX, ST_IZ, ST_OX, ST_OZ,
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


@cache
def _strand_columns() -> dict[str, np.ndarray]:
    """The strand table as columns (read and parsed once per process): bodies and groups as
    indices, every number as floats, each strand's share of its group's PCSA, its scaling rule and
    whether it is abdominal."""
    groups = group_table()
    rows = read_table("muscle_strands")
    wsum: dict[str, float] = {}
    for r in rows:  # the group's PCSA is split by the weights, normalised against rounding
        wsum[r["group"]] = wsum.get(r["group"], 0.0) + float(r["weight"])
    col = {k: np.array([float(r[k]) for r in rows]) for k in ("ox", "oz", "ix", "iz", "oy", "iy", "extra_length")}
    col["bo"] = np.array([BODY_NAMES.index(r["origin_body"]) for r in rows])
    col["bi"] = np.array([BODY_NAMES.index(r["insertion_body"]) for r in rows])
    col["group"] = np.array([GROUPS.index(r["group"]) for r in rows], dtype=float)
    col["pcsa"] = np.array([float(groups[r["group"]]["pcsa_cm2"]) * 1e-4 * float(r["weight"]) / wsum[r["group"]]
                            for r in rows])
    col["rectus"] = np.array([groups[r["group"]]["scaling"] == "rectus" for r in rows])
    if not all(groups[r["group"]]["scaling"] in ("erector", "rectus") for r in rows):
        raise KeyError("muscle_groups.csv: a group's scaling is neither 'erector' nor 'rectus'")
    col["abdominal"] = np.array([int(groups[r["group"]]["abdominal"]) for r in rows], dtype=float)
    for v in col.values():
        v.flags.writeable = False
    return col


def strand_array(subject: "str | int", body_cg: np.ndarray, scale: float, pcsa_sf: float = C.PCSA_SF,
                 isostress_sf: float = C.ISOSTRESS_SF, edotmax: float = C.EDOTMAX,
                 disp_sf: tuple = (1.0, 1.0, 1.0)) -> np.ndarray:
    """(n, NST) strand array for ``subject``; ``body_cg`` (NB, 2) the reference body CGs.

    Attachments scale with the subject's geometry; pelvic attachments widen laterally with the
    ischium breadth ratio (Cox); ``disp_sf`` scales the attachment offsets (x, y, z) of
    the sensitivity study (dispSFx/y/z).
    """
    c = _strand_columns()
    bo, bi = c["bo"], c["bi"]
    ratio = np.where(c["rectus"], subject.pcsa_rectus, subject.pcsa_erector)
    pcsa = c["pcsa"] * ratio * pcsa_sf
    sacrum = BODY_NAMES.index("Sacrum")
    yo = c["oy"] * scale * np.where(bo == sacrum, subject.ischium_breadth, 1.0)
    yi = c["iy"] * scale * np.where(bi == sacrum, subject.ischium_breadth, 1.0)
    # offsets from each body's CG, scaled per axis for the sensitivity study
    rox = (c["ox"] * scale - body_cg[bo, 0]) * disp_sf[0]
    roz = (c["oz"] * scale - body_cg[bo, 1]) * disp_sf[2]
    rix = (c["ix"] * scale - body_cg[bi, 0]) * disp_sf[0]
    riz = (c["iz"] * scale - body_cg[bi, 1]) * disp_sf[2]
    dy = (yi - yo) * disp_sf[1]
    extra = c["extra_length"] * scale
    dx = body_cg[bi, 0] + rix - body_cg[bo, 0] - rox
    dz = body_cg[bi, 1] + riz - body_cg[bo, 1] - roz
    l0 = np.sqrt((dx * dx + dz * dz) + dy * dy) + extra
    vmax = edotmax * C.EDOTMAX_LENGTH_SCALE * l0
    out = np.zeros((bo.size, NST))
    for j, v in ((ST_BO, bo), (ST_OX, rox), (ST_OZ, roz), (ST_BI, bi), (ST_IX, rix), (ST_IZ, riz),
                 (ST_DY2, dy * dy), (ST_EXTRA, extra), (ST_F0, 2.0 * pcsa * (C.SIGMA_MAX * isostress_sf)),
                 (ST_INV_L0, 1.0 / l0), (ST_INV_VMAX, 1.0 / vmax), (ST_GROUP, c["group"]),
                 (ST_ABD, c["abdominal"])):
        out[:, j] = v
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
