"""Hill-type muscle strands (brief section 4): kernels on flat arrays, and their assembly from data.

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

from . import constants as C
from .data import read_table
from .planar import FAST, rotate
from .layout import (
    BODY_NAMES, GROUPS, MP_DAMP, MP_E0, MP_FVML, MP_FVSH, MP_INV_FVSH, MP_INV_PE, MP_INV_SK, MP_KPE,
    MP_KPE_E0, MP_SK, MP_TAU_ACT,
    MP_TAU_DEACT, MP_U, NG, NMP, NQ, NST, ST_ABD, ST_BI, ST_BO, ST_DY2, ST_EXTRA, ST_F0,
    ST_GROUP, ST_INV_L0, ST_INV_VMAX, ST_IX, ST_IZ, ST_OX, ST_OZ,
)



@njit(cache=True, inline="always", fastmath=FAST)
def _exp_taylor(x):
    """exp(x) for |x| < 0.5: degree-10 Taylor polynomial (relative error < 2e-11)."""
    p = 1.0 / 3628800.0
    p = 1.0 / 362880.0 + x * p
    p = 1.0 / 40320.0 + x * p
    p = 1.0 / 5040.0 + x * p
    p = 1.0 / 720.0 + x * p
    p = 1.0 / 120.0 + x * p
    p = 1.0 / 24.0 + x * p
    p = 1.0 / 6.0 + x * p
    p = 0.5 + x * p
    p = 1.0 + x * p
    return 1.0 + x * p


@njit(cache=True, inline="always", fastmath=FAST)
def exp_near_zero(x):
    """exp(x), several times cheaper than the libm call: the Taylor polynomial for |x| < 0.5, and
    for |x| < 8 the polynomial at x/16 raised to the 16th power by four squarings (relative error
    < 1e-9); libm beyond. Muscle strains stay near 0 in most steps; impacts stretch them further."""
    ax = abs(x)
    if ax < 0.5:
        return _exp_taylor(x)
    if ax < 8.0:
        y = _exp_taylor(0.0625 * x)
        y *= y
        y *= y
        y *= y
        return y * y
    return math.exp(x)


@njit(cache=True, inline="always", fastmath=FAST)
def force_length(l_rel, sk):
    """Winters-type active force-length: exp(-((l~ - 1)/sk)^2); 1 at the optimal length."""
    x = (l_rel - 1.0) / sk
    return exp_near_zero(-x * x)


@njit(cache=True, inline="always", fastmath=FAST)
def force_velocity(v_rel, fvml, fvsh):
    """Hill force-velocity: 0 at v~ <= -1 (vmax shortening), 1 at rest, toward fvml lengthening."""
    if v_rel < 0.0:
        if v_rel <= -1.0:
            return 0.0
        return (1.0 + v_rel) / (1.0 - v_rel / fvsh)
    return (1.0 + fvml * v_rel / fvsh) / (1.0 + v_rel / fvsh)


@njit(cache=True, inline="always", fastmath=FAST)
def passive_force_length(l_rel, kpe, e0):
    """Thelen (2003) passive force-length, in F0: zero below the optimal length."""
    if l_rel <= 1.0:
        return 0.0
    return (exp_near_zero(kpe * (l_rel - 1.0) / e0) - 1.0) / (math.exp(kpe) - 1.0)


@njit(cache=True, inline="always", fastmath=FAST)
def hill_force(l_rel, v_rel, a, mus):
    """Strand tension in units of F0 (>= 0)."""
    f = (a * force_length(l_rel, mus[MP_SK]) * force_velocity(v_rel, mus[MP_FVML], mus[MP_FVSH])
         + passive_force_length(l_rel, mus[MP_KPE], mus[MP_E0]) + mus[MP_DAMP] * v_rel)
    return f if f > 0.0 else 0.0


@njit(cache=True, fastmath=FAST, inline="always")
def apply_strands(q, v, work, strands, mus, act, cache):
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
        l3 = math.sqrt(dx * dx + dz * dz + strands[k, ST_DY2])
        inv_l3 = 1.0 / l3
        l_rel = (l3 + strands[k, ST_EXTRA]) * strands[k, ST_INV_L0]
        v_rel = (dx * ddx + dz * ddz) * inv_l3 * strands[k, ST_INV_VMAX]
        g = int(strands[k, ST_GROUP])
        x = (l_rel - 1.0) * inv_sk
        fl = exp_near_zero(-x * x)
        if v_rel < 0.0:
            fv = (1.0 + v_rel) / (1.0 - v_rel * inv_fvsh) if v_rel > -1.0 else 0.0
        else:
            fv = (1.0 + fvml * v_rel * inv_fvsh) / (1.0 + v_rel * inv_fvsh)
        f = act[g] * fl * fv + damp * v_rel
        if l_rel > 1.0:
            f += (exp_near_zero(kpe_e0 * (l_rel - 1.0)) - 1.0) * inv_pe
        if f < 0.0:
            f = 0.0
        f *= strands[k, ST_F0]
        cache[NQ + g] += f
        t_abd += f * strands[k, ST_ABD]
        # sagittal part along the strand, pulling the insertion toward the origin
        fs = f * inv_l3
        fx = fs * dx
        fz = fs * dz
        cache[3 * bo] += fx
        cache[3 * bo + 1] += fz
        cache[3 * bo + 2] += roz * fx - rox * fz
        cache[3 * bi] -= fx
        cache[3 * bi + 1] -= fz
        cache[3 * bi + 2] -= riz * fx - rix * fz
    cache[NQ + NG] = t_abd
    return t_abd


@njit(cache=True)
def update_activation(act, mus, decay_act, decay_deact):
    """One step of first-order activation dynamics toward the targets (exact for a held target)."""
    for g in range(NG):
        u = mus[MP_U + g]
        e = decay_act if u > act[g] else decay_deact
        act[g] = u + (act[g] - u) * e


def activation_decays(mus: np.ndarray, dt: float) -> tuple[float, float]:
    return math.exp(-dt / mus[MP_TAU_ACT]), math.exp(-dt / mus[MP_TAU_DEACT])


# ---------------------------------------------------------------------------------------------
# assembly from data
# ---------------------------------------------------------------------------------------------
def group_table() -> dict[str, dict]:
    """Rows of data/muscle_groups.csv keyed by group code."""
    return {r["group"]: r for r in read_table("muscle_groups")}


def muscle_parameters(target, sk=C.FL_SHAPE_SK, fvml=C.FV_MAX_LENGTHENING, fvsh=C.FV_SHAPE) -> np.ndarray:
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


def strand_array(subject, body_cg: np.ndarray, scale: float, pcsa_sf: float = C.PCSA_SF,
                 isostress_sf: float = C.ISOSTRESS_SF, edotmax: float = C.EDOTMAX,
                 disp_sf=(1.0, 1.0, 1.0)) -> np.ndarray:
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
