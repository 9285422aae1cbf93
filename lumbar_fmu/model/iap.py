"""The intra-abdominal pressure's parameters from the study (Cox): the 8.67 L abdomen, its bulk
modulus, the diaphragm and pelvic-floor centres and the abdominal wall's coupling
(``kernels.iap`` applies them)."""
from __future__ import annotations

import numpy as np

from ..kernels.layout import (
    IP_AREA, IP_DX, IP_DZ, IP_FX, IP_FZ, IP_KV, IP_LAMBDA, IP_ON, IP_PREF, IP_VREF, NIP, SACRUM,
    T11,
)
from ..parameters import constants as C


def bulk_modulus() -> float:
    """K = E / (3 (1 - 2 nu)) (Pa), Cox."""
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
