"""Injury risk and criteria (Cox).

- T12/L1 fracture risk: Weibull P = 1 - exp(-(F/s)^k) of the peak axial compression. M50:
  k = 3.199, s = 5873 N (50 % at 5237 N). Female subjects scale the force by the T12/L1
  endplate-area ratio (F50 0.871, F85 1.027): P_f(F) = P_M50(F / ratio). The named curves of
  ``risk_weibull.csv`` (Cox, Table 15) are available by name.
- DRIz: single-DOF oscillator (wn 52.9 rad/s, zeta 0.224) driven by the seat acceleration;
  DRI = wn^2 x_max / g.
- 14 CFR 25.562 lumbar criterion: pelvis-lumbar compression at most 6672 N.
- Strain energy: integral of F dz over the driver displacement (the integrator accumulates it).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..errors import InputError
from ..parameters import constants as C
from ..parameters.subjects import Subject, get_subject
from ..parameters.tables import read_table


@njit(cache=True)
def weibull_probability(force: float, shape: float, scale: float) -> float:
    """Weibull probability 1 - exp(-(F/scale)^shape) of one force (N); zero for F <= 0."""
    f = max(force, 0.0)
    return 1.0 - math.exp(-((f / scale) ** shape))


@njit(cache=True)
def driz_of(x_max: float, omega: float, gravity: float) -> float:
    """DRIz from the peak compression ``x_max`` (m) of the DRI oscillator of ``omega`` (rad/s)."""
    return omega * omega * max(x_max, 0.0) / gravity


def weibull(force: float | np.ndarray, shape: float, scale: float) -> float | np.ndarray:
    """Weibull probability 1 - exp(-(F/scale)^shape); zero for F <= 0 (N). A float for a scalar
    force, an array for an array."""
    if np.ndim(force) == 0:
        return float(weibull_probability(float(force), shape, scale))
    f = np.maximum(np.asarray(force, dtype=float), 0.0)
    return 1.0 - np.exp(-((f / scale) ** shape))


def weibull_inverse(p: float, shape: float, scale: float) -> float:
    """Force (N) at probability ``p``."""
    if not 0.0 < p < 1.0:
        raise InputError(f"probability {p!r} outside the accepted range 0 < p < 1")
    return scale * (-math.log(1.0 - p)) ** (1.0 / shape)


def t12l1_risk(force: float | np.ndarray, subject: "str | Subject" = "M50") -> float | np.ndarray:
    """T12/L1 fracture probability at peak compression ``force`` (N) for ``subject``: the M50
    curve at the force divided by the subject's T12/L1 endplate-area ratio."""
    s = get_subject(subject)
    return weibull(np.asarray(force, dtype=float) / s.risk_force, C.RISK_SHAPE_M50, C.RISK_SCALE_M50)


def named_curves() -> dict[str, tuple[float, float]]:
    """The curves of ``risk_weibull.csv``: name -> (shape, scale N)."""
    return {r["curve"]: (float(r["shape"]), float(r["scale_N"])) for r in read_table("risk_weibull")}


def curve_risk(force: float | np.ndarray, curve: str) -> float | np.ndarray:
    """Probability at ``force`` (N) on the named curve of ``risk_weibull.csv``."""
    curves = named_curves()
    if curve not in curves:
        raise InputError(f"unknown risk curve {curve!r}: accepted {', '.join(curves)}")
    k, s = curves[curve]
    return weibull(force, k, s)


def driz_from_peak(x_max: float) -> float:
    """DRIz from the peak compression ``x_max`` (m) of the DRI oscillator."""
    return float(driz_of(float(x_max), C.DRI_OMEGA, C.GRAVITY))


def driz(time: np.ndarray, az: np.ndarray) -> float:
    """DRIz of a kinematic seat acceleration history ``az`` (m/s^2) at ``time`` (s).

    Exact solution of x'' + 2 zeta wn x' + wn^2 x = az for piecewise-linear input (scipy.signal.lsim
    with first-order hold); an independent check of the integrator's DRIz oscillator.
    """
    from scipy.signal import lsim

    time = np.asarray(time, dtype=float)
    az = np.asarray(az, dtype=float)
    w, z = C.DRI_OMEGA, C.DRI_ZETA
    _, x, _ = lsim(([1.0], [1.0, 2 * z * w, w * w]), az, time, interp=True)
    return driz_from_peak(float(np.max(x)))


def faa_lumbar(load_peak: float) -> dict:
    """14 CFR 25.562 lumbar check of the peak pelvis-lumbar compression (N)."""
    return {"limit_N": C.FAA_LUMBAR_LIMIT, "peak_N": float(load_peak),
            "pass": bool(load_peak <= C.FAA_LUMBAR_LIMIT),
            "margin_N": float(C.FAA_LUMBAR_LIMIT - load_peak)}


def risk_summary(risk: float, t12l1_peak: float) -> dict:
    """The ``risk`` block of the JSON outputs: the subject's T12/L1 risk, the peak that produced
    it, and each named curve of ``risk_weibull.csv`` at that peak."""
    return {"T12L1": float(risk), "T12L1_Fz_peak": float(t12l1_peak),
            "curves_at_peak": {n: float(weibull(t12l1_peak, k, sc)) for n, (k, sc) in named_curves().items()}}
