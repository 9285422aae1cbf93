"""The passive trunk tissue's columns from data (Cox): two Prony-series columns of
``passive_muscle.csv`` between the pelvis and the T11/torso body (``kernels.tissue`` integrates
them)."""
from __future__ import annotations

import numpy as np

from ..kernels.layout import NTS, SACRUM, T11, TS_AX, TS_AZ, TS_BA, TS_BB, TS_BETA, TS_BX, TS_BZ, TS_K, TS_KINF, TS_L0
from ..parameters import constants as C
from ..parameters.tables import read_table


def ogden_shear_modulus() -> float:
    """Initial shear modulus of the one-term Ogden law: mu1 alpha1 / 2 (Pa)."""
    return C.OGDEN_MU1 * C.OGDEN_ALPHA1 / 2.0


def tissue_array(body_cg: np.ndarray, scale: float, pass_stiff_sf: float = C.PASS_STIFF_SF,
                 elr_sf: float = C.ELR_SF) -> np.ndarray:
    """(2, NTS) columns: posterior and anterior, pelvis to T11, at the reference posture."""
    prony = [(float(r["G_Pa"]), float(r["beta_per_s"])) for r in read_table("passive_muscle")]
    out = np.zeros((2, NTS))
    for k, ((a, b), area) in enumerate(((C.TISSUE_POSTERIOR, C.TISSUE_AREA_POSTERIOR),
                                        (C.TISSUE_ANTERIOR, C.TISSUE_AREA_ANTERIOR))):
        pa = np.array(a) * scale
        pb = np.array(b) * scale
        length = float(np.linalg.norm(pb - pa))
        area = area * scale * scale
        out[k, TS_BA] = SACRUM
        out[k, TS_AX:TS_AZ + 1] = pa - body_cg[SACRUM]
        out[k, TS_BB] = T11
        out[k, TS_BX:TS_BZ + 1] = pb - body_cg[T11]
        out[k, TS_L0] = length
        out[k, TS_KINF] = 3.0 * ogden_shear_modulus() * area / length * pass_stiff_sf
        for i, (g, beta) in enumerate(prony):
            out[k, TS_K + i] = 3.0 * g * area / length * pass_stiff_sf * elr_sf
            out[k, TS_BETA + i] = beta
    return out
