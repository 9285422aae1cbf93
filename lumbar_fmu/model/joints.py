"""The joint-law array of a subject (Cox): per joint the axial, shear and bending laws
with their dampers, scaled from the M50 tables (``subject_scaling.csv``) by the subject's ratios."""
from __future__ import annotations

import numpy as np

from ..kernels.layout import (
    JL_AREA, JL_CAX, JL_CB, JL_CS, JL_KB, JL_KB0, JL_KC, JL_KS, JL_KT, JL_PHIREF, JL_TOE, NJ, NJL,
)
from ..parameters import constants as C
from ..parameters.anatomy import JOINT_NAMES
from ..parameters.subjects import Subject
from ..parameters.tables import read_table
from .parameter_sets import JointParameters


def _axial_and_shear(subject: Subject) -> tuple[dict[str, float], dict[str, float]]:
    """Relative compressive stiffness E*A/L and endplate area (cm^2) per joint, M50 tables."""
    ea_l, area = {}, {}
    names = {"T12/L1": "T12L1", "L1/L2": "L1L2", "L2/L3": "L2L3", "L3/L4": "L3L4", "L4/L5": "L4L5"}
    for r in read_table("subject_scaling"):
        if r["dimension"] in names:
            j = names[r["dimension"]]
            if r["group"] == "compression_stiffness":
                ea_l[j] = float(r["M50"])
            elif r["group"] == "endplate_area":
                area[j] = float(r["M50"])
    ea_l["L5S1"] = C.L5S1_AXIAL_FACTOR * ea_l["L4L5"]
    ea_l["T11T12"] = C.T11T12_AREA_FACTOR * ea_l["T12L1"]
    area["L5S1"] = area["L4L5"]
    area["T11T12"] = C.T11T12_AREA_FACTOR * area["T12L1"]
    rel = {j: ea_l[j] / ea_l["T12L1"] * subject.compression[j] for j in JOINT_NAMES}
    shear_area = {j: area[j] * subject.endplate[j] for j in JOINT_NAMES}
    return rel, shear_area


def joint_laws(subject: Subject, params: JointParameters = JointParameters()) -> np.ndarray:
    """(NJ, NJL) joint-law array for ``subject``."""
    rel, area = _axial_and_shear(subject)
    jl = np.zeros((NJ, NJL))
    scale = params.bend_sf * subject.bending
    for j, name in enumerate(JOINT_NAMES):
        kc = params.com_sf * params.k_compression_qs * rel[name]
        jl[j, JL_KC] = kc
        jl[j, JL_TOE] = params.compression_toe
        jl[j, JL_KT] = params.tension_ratio * kc
        jl[j, JL_CAX] = C.C_AXIAL * params.dmpt_sf
        jl[j, JL_KS] = C.K_SHEAR_PER_AREA * area[name] * params.shear_sf
        jl[j, JL_CS] = C.C_SHEAR * params.dmpt_sf
        jl[j, JL_CB] = C.C_BEND * params.dmpr_sf
        jl[j, JL_AREA] = area[name] * 1e-4
        if name == "L5S1":
            kb = C.K_BEND_NM_PER_DEG / C.DEG * scale
            jl[j, JL_KB] = kb
            jl[j, JL_KB0] = C.L5S1_NEUTRAL_ZONE_FRACTION * kb
            jl[j, JL_PHIREF] = C.L5S1_PHI_REF
        else:
            kb = params.k_bend_upper * scale
            jl[j, JL_KB] = kb
            jl[j, JL_KB0] = kb
            jl[j, JL_PHIREF] = 0.0
    return jl
