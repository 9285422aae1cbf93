"""Intra-abdominal pressure (brief section 5): a fluid-filled abdominal volume.

The volume spans from the pelvic floor (on the pelvis) to the diaphragm (on the T11/torso body):
    V = A H - lambda T_abd,      p = p_ref + (K / V0) (V_ref - V)
with H the distance between the two centres, A = V0 / H0 the cavity's cross-section, K the bulk
modulus from E and nu of the brief, and T_abd the tension of the abdominal-wall muscles (EO, IO, RA):
their pull takes the wall in. The pressure pushes diaphragm and pelvic floor apart with force p A
along the line between them: a load path in parallel with the spine. ``V_ref`` is set by the
baseline equilibration (``equilibrium.py``) so that p equals the baseline (933 Pa) at rest.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import constants as C
from .planar import rotate
from .layout import (
    IP_AREA, IP_DX, IP_DZ, IP_FX, IP_FZ, IP_KV, IP_LAMBDA, IP_ON, IP_PREF, IP_VREF, NIP, OUT_IAP,
    SACRUM, T11,
)


@njit(cache=True, inline="always")
def apply_iap(q, work, iap, t_abd, acc, out):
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
    acc[3 * T11] += fx
    acc[3 * T11 + 1] += fz
    acc[3 * T11 + 2] += rdz * fx - rdx * fz
    acc[3 * SACRUM] -= fx
    acc[3 * SACRUM + 1] -= fz
    acc[3 * SACRUM + 2] -= rfz * fx - rfx * fz
    return p


def bulk_modulus() -> float:
    """K = E / (3 (1 - 2 nu)) (Pa), brief section 5."""
    return C.IAP_E / (3.0 * (1.0 - 2.0 * C.IAP_NU))


def iap_array(on: bool, body_cg: np.ndarray, scale: float, abdominal_f0: float,
              baseline: float = C.IAP_BASELINE) -> np.ndarray:
    """(NIP,) IAP parameters. ``abdominal_f0``: summed F0 of the abdominal strands (N), which sets
    the wall coupling lambda (IAP_MAX_RISE at full abdominal activation). V_ref starts at the
    reference volume; the baseline equilibration replaces it."""
    iap = np.zeros(NIP)
    iap[IP_ON] = 1.0 if on else 0.0
    v0 = C.IAP_VOLUME * scale ** 3
    pd = np.array(C.IAP_DIAPHRAGM) * scale
    pf = np.array(C.IAP_FLOOR) * scale
    h0 = float(np.linalg.norm(pd - pf))
    iap[IP_KV] = bulk_modulus() / v0
    iap[IP_AREA] = v0 / h0
    iap[IP_DX:IP_DZ + 1] = pd - body_cg[T11]
    iap[IP_FX:IP_FZ + 1] = pf - body_cg[SACRUM]
    iap[IP_VREF] = v0
    iap[IP_LAMBDA] = C.IAP_MAX_RISE / iap[IP_KV] / abdominal_f0 if abdominal_f0 > 0 else 0.0
    iap[IP_PREF] = baseline
    return iap
