"""Hill-type muscle strands (Cox): the force kernels on flat arrays.

Force of one strand (both sides of the bilateral pair), along its line:
    F = F0 [a f_l(l~) f_v(v~) + f_pe(l~) + d v~],  F >= 0 (a muscle pulls, never pushes)
with F0 = PCSA sigma_max, l~ = L / L0, v~ = (dL/dt) / vmax (lengthening positive). The sagittal
model carries the force's sagittal part F L_sag / L_3D; the lateral offset of the two ends is kept
(``ST_DY2``) for that projection and for the 3D length. Activation follows first-order dynamics
toward the target u: da/dt = (u - a) / tau, tau = tau_act when u > a, else tau_deact.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .layout import (
    MP_DAMP, MP_E0, MP_FVML, MP_FVSH, MP_INV_FVSH, MP_INV_PE, MP_INV_SK, MP_KPE, MP_KPE_E0, MP_SK,
    NG, NQ, ST_ABD, ST_BI, ST_BO, ST_DY2, ST_EXTRA, ST_F0, ST_GROUP, ST_INV_L0, ST_INV_VMAX, ST_IX,
    ST_IZ, ST_OX, ST_OZ,
)
from .planar import FAST, apply_pair, fma, rotate


@njit(cache=True, inline="always", fastmath=FAST)
def _exp_taylor(x: float) -> float:
    """exp(x) for |x| < 0.5: degree-10 Taylor polynomial (relative error < 2e-11)."""
    p = 1.0 / 3628800.0
    p = fma(x, p, 1.0 / 362880.0)
    p = fma(x, p, 1.0 / 40320.0)
    p = fma(x, p, 1.0 / 5040.0)
    p = fma(x, p, 1.0 / 720.0)
    p = fma(x, p, 1.0 / 120.0)
    p = fma(x, p, 1.0 / 24.0)
    p = fma(x, p, 1.0 / 6.0)
    p = fma(x, p, 0.5)
    p = fma(x, p, 1.0)
    return fma(x, p, 1.0)


#: |x| below which ``exp_near_zero`` takes the polynomial
POLY_EXP = 8.0


@njit(cache=True, inline="always", fastmath=FAST)
def exp_poly(x: float) -> float:
    """exp(x) for |x| < POLY_EXP: the Taylor polynomial for |x| < 0.5, else the polynomial at x/16
    raised to the 16th power by four squarings (relative error < 1e-9). Branch-free (selects), so
    that a loop over cases (``lanes``) vectorises it."""
    small = abs(x) < 0.5
    y = _exp_taylor(x if small else 0.0625 * x)
    y16 = y * y
    y16 *= y16
    y16 *= y16
    y16 *= y16
    return y if small else y16


@njit(cache=True, inline="always", fastmath=FAST)
def exp_near_zero(x: float) -> float:
    """exp(x), several times cheaper than the libm call: ``exp_poly`` for |x| < POLY_EXP, libm
    beyond. Muscle strains stay near 0 in most steps; impacts stretch them further."""
    if abs(x) < POLY_EXP:
        return exp_poly(x)
    return math.exp(x)


@njit(cache=True, inline="always", fastmath=FAST)
def strand_active(l_rel: float, v_rel: float, a: float, inv_sk: float, fvml: float, inv_fvsh: float,
                  damp: float, exact: bool, small: bool) -> float:
    """The active and damping part of ``strand_tension``: a f_l f_v + d v~. ``exact``: f_l by
    ``exp_near_zero``; else by ``exp_poly``, or, with ``small`` (the caller knows |x| < 0.5),
    by its polynomial alone (the same value). f_v as one division of the branch's numerator by
    its denominator."""
    x = (l_rel - 1.0) * inv_sk
    e = -x * x
    fl = exp_near_zero(e) if exact else (_exp_taylor(e) if small else exp_poly(e))
    shortening = v_rel < 0.0
    num = (1.0 + v_rel) if shortening else (1.0 + fvml * v_rel * inv_fvsh)
    den = (1.0 - v_rel * inv_fvsh) if shortening else (1.0 + v_rel * inv_fvsh)
    fv = num / den
    if v_rel <= -1.0:
        fv = 0.0
    return a * fl * fv + damp * v_rel


@njit(cache=True, inline="always", fastmath=FAST)
def strand_passive(l_rel: float, kpe_e0: float, inv_pe: float, exact: bool) -> float:
    """The passive part of ``strand_tension`` (taken where l~ > 1), in F0."""
    e = kpe_e0 * (l_rel - 1.0)
    return ((exp_near_zero(e) if exact else exp_poly(e)) - 1.0) * inv_pe


@njit(cache=True, inline="always", fastmath=FAST)
def strand_tension(l_rel: float, v_rel: float, a: float, inv_sk: float, fvml: float, inv_fvsh: float,
                   kpe_e0: float, inv_pe: float, damp: float) -> float:
    """Tension of a strand in units of F0 (>= 0) at relative length ``l_rel`` and lengthening
    rate ``v_rel``, activation ``a`` (the ``mus`` shape parameters, inverted where the kernel
    divides). The fast form of ``hill_force``; ``lane_dynamics`` sums the same parts for many
    cases at once."""
    f = strand_active(l_rel, v_rel, a, inv_sk, fvml, inv_fvsh, damp, True, False)
    if l_rel > 1.0:
        f += strand_passive(l_rel, kpe_e0, inv_pe, True)
    if f < 0.0:  # (NaN passes, for the valid-range check)
        f = 0.0
    return f


@njit(cache=True, inline="always", fastmath=FAST)
def strand_exp_args(l_rel: float, inv_sk: float, kpe_e0: float) -> float:
    """The largest magnitude of the arguments ``strand_tension`` gives its ``exp``."""
    x = (l_rel - 1.0) * inv_sk
    m = x * x
    p = abs(kpe_e0 * (l_rel - 1.0))
    return p if l_rel > 1.0 and p > m else m


@njit(cache=True, inline="always", fastmath=FAST)
def force_length(l_rel: float, sk: float) -> float:
    """Winters-type active force-length: exp(-((l~ - 1)/sk)^2); 1 at the optimal length."""
    x = (l_rel - 1.0) / sk
    return exp_near_zero(-x * x)


@njit(cache=True, inline="always", fastmath=FAST)
def force_velocity(v_rel: float, fvml: float, fvsh: float) -> float:
    """Hill force-velocity: 0 at v~ <= -1 (vmax shortening), 1 at rest, toward fvml lengthening."""
    if v_rel < 0.0:
        if v_rel <= -1.0:
            return 0.0
        return (1.0 + v_rel) / (1.0 - v_rel / fvsh)
    return (1.0 + fvml * v_rel / fvsh) / (1.0 + v_rel / fvsh)


@njit(cache=True, inline="always", fastmath=FAST)
def passive_force_length(l_rel: float, kpe: float, e0: float) -> float:
    """Thelen (2003) passive force-length, in F0: zero below the optimal length."""
    if l_rel <= 1.0:
        return 0.0
    return (exp_near_zero(kpe * (l_rel - 1.0) / e0) - 1.0) / (math.exp(kpe) - 1.0)


@njit(cache=True, inline="always", fastmath=FAST)
def hill_force(l_rel: float, v_rel: float, a: float, mus: np.ndarray) -> float:
    """Strand tension in units of F0 (>= 0)."""
    f = (a * force_length(l_rel, mus[MP_SK]) * force_velocity(v_rel, mus[MP_FVML], mus[MP_FVSH])
         + passive_force_length(l_rel, mus[MP_KPE], mus[MP_E0]) + mus[MP_DAMP] * v_rel)
    return f if f > 0.0 else 0.0


@njit(cache=True, fastmath=FAST, inline="always")
def apply_strands(q: np.ndarray, v: np.ndarray, work: np.ndarray, strands: np.ndarray,
                  mus: np.ndarray, act: np.ndarray, cache: np.ndarray) -> float:
    """Evaluate every strand into ``cache``: generalized forces (first NQ values), the 11 group
    tensions (next NG), the total tension of the abdominal-wall strands (last value, N), which
    raises the intra-abdominal pressure. ``act``: the 11 group activations; ``work``: the bodies'
    cos/sin. Written for speed (one square root and two divisions per strand); ``hill_force`` is
    the reference form of the same law.
    """
    nb = work.shape[0] // 2
    for i in range(NQ + NG + 1):
        cache[i] = 0.0
    inv_sk = mus[MP_INV_SK]
    fvml = mus[MP_FVML]
    inv_fvsh = mus[MP_INV_FVSH]
    kpe_e0 = mus[MP_KPE_E0]
    inv_pe = mus[MP_INV_PE]
    damp = mus[MP_DAMP]
    t_abd = 0.0
    for k in range(strands.shape[0]):
        bo = int(strands[k, ST_BO])
        bi = int(strands[k, ST_BI])
        co = work[bo]
        so = work[nb + bo]
        ci = work[bi]
        si = work[nb + bi]
        rox, roz = rotate(strands[k, ST_OX], strands[k, ST_OZ], co, so)
        rix, riz = rotate(strands[k, ST_IX], strands[k, ST_IZ], ci, si)
        dx = q[3 * bi] + rix - q[3 * bo] - rox
        dz = q[3 * bi + 1] + riz - q[3 * bo + 1] - roz
        wo = v[3 * bo + 2]
        wi = v[3 * bi + 2]
        ddx = v[3 * bi] + wi * riz - v[3 * bo] - wo * roz
        ddz = v[3 * bi + 1] - wi * rix - v[3 * bo + 1] + wo * rox
        l3 = math.sqrt(fma(dx, dx, fma(dz, dz, strands[k, ST_DY2])))
        inv_l3 = 1.0 / l3
        l_rel = (l3 + strands[k, ST_EXTRA]) * strands[k, ST_INV_L0]
        v_rel = fma(dx, ddx, dz * ddz) * inv_l3 * strands[k, ST_INV_VMAX]
        g = int(strands[k, ST_GROUP])
        f = strand_tension(l_rel, v_rel, act[g], inv_sk, fvml, inv_fvsh, kpe_e0, inv_pe, damp)
        f *= strands[k, ST_F0]
        cache[NQ + g] += f
        t_abd += f * strands[k, ST_ABD]
        # sagittal part along the strand, pulling the insertion toward the origin
        fs = f * inv_l3
        fx = fs * dx
        fz = fs * dz
        apply_pair(cache, bo, rox, roz, bi, rix, riz, fx, fz)
    cache[NQ + NG] = t_abd
    return t_abd
