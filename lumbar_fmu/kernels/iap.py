"""Intra-abdominal pressure (Cox): a fluid-filled abdominal volume.

The volume spans from the pelvic floor (on the pelvis) to the diaphragm (on the T11/torso body):
    V = A H - lambda T_abd,      p = p_ref + (K / V0) (V_ref - V)
with H the distance between the two centres, A = V0 / H0 the cavity's cross-section, K the bulk
modulus from the study's E and nu, and T_abd the tension of the abdominal-wall muscles (EO, IO, RA):
their pull takes the wall in. The pressure pushes diaphragm and pelvic floor apart with force p A
along the line between them: a load path in parallel with the spine. ``V_ref`` is set by the
baseline equilibration (``solve/equilibrium.py``) so that p equals the baseline (933 Pa) at rest.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .layout import (
    IP_AREA, IP_DX, IP_DZ, IP_FX, IP_FZ, IP_KV, IP_LAMBDA, IP_ON, IP_PREF, IP_VREF, OUT_IAP,
    SACRUM, T11,
)
from .planar import apply_pair, rotate


@njit(cache=True, inline="always")
def apply_iap(q: np.ndarray, work: np.ndarray, iap: np.ndarray, t_abd: float, acc: np.ndarray,
              out: np.ndarray) -> float:
    """Add the pressure's forces to ``acc`` and the pressure to ``out``; returns it (Pa)."""
    if iap[IP_ON] == 0.0:
        out[OUT_IAP] = 0.0
        return 0.0
    nb = work.shape[0] // 2
    ct, st = work[T11], work[nb + T11]
    cp, sp = work[SACRUM], work[nb + SACRUM]
    rdx, rdz = rotate(iap[IP_DX], iap[IP_DZ], ct, st)
    rfx, rfz = rotate(iap[IP_FX], iap[IP_FZ], cp, sp)
    dx = q[3 * T11] + rdx - q[3 * SACRUM] - rfx
    dz = q[3 * T11 + 1] + rdz - q[3 * SACRUM + 1] - rfz
    h = math.sqrt(dx * dx + dz * dz)
    volume = iap[IP_AREA] * h - iap[IP_LAMBDA] * t_abd
    p = iap[IP_PREF] + iap[IP_KV] * (iap[IP_VREF] - volume)
    out[OUT_IAP] = p
    f = p * iap[IP_AREA] / h
    fx = f * dx
    fz = f * dz
    apply_pair(acc, T11, rdx, rdz, SACRUM, rfx, rfz, fx, fz)
    return p
