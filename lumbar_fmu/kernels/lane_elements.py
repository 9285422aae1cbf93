"""The force elements of ``dynamics.evaluate`` for every lane (``lane_layout``): the muscle
strands (``strands.apply_strands``), the passive tissue columns, the intra-abdominal pressure, the
backrest. Each reads the bodies it joins from the gathered kinematics ``K``, writes its
contributions into ``X`` and then sums them into the slab's rows (``lane_rows``): no loop writes
rows of an array it reads at distances unknown when it compiles, so that LLVM vectorises them."""
from __future__ import annotations

import math

import numpy as np
from numba import njit


from .backrest import BACK_SLIP_SPEED
from .lane_layout import (
    K_ACT, K_C, K_Q, K_S, K_V, LANES, OFF_NSTRANDS, OFF_NTISSUE, OFF_STRANDS, OFF_TISSUE, P_IAP,
    P_MUS, P_OPT, S_ACC, S_CS, S_OUT, S_VP, X_F, X_W,
)
from .layout import (
    DRV_VX, DRV_VZ, DRV_X, IMC, IP_AREA, IP_DX, IP_DZ, IP_FX, IP_FZ, IP_KV, IP_LAMBDA, IP_PREF,
    IP_VREF, IQ, ISEAT, ITIS, MP_DAMP, MP_FVML, MP_INV_FVSH, MP_INV_PE, MP_INV_SK, MP_KPE_E0, NB,
    NG, NMC, NPRONY, NQ, NST, NTS, OPT_BACK_C, OPT_BACK_K, OPT_BACK_MU, OPT_BACK_RX, OPT_BACK_RZ,
    OPT_BACK_X0, OUT_BACK_FN, OUT_BACK_FT, OUT_IAP, OUT_TISSUE, SACRUM, ST_ABD, ST_BI, ST_BO,
    ST_DY2, ST_EXTRA, ST_F0, ST_GROUP, ST_INV_L0, ST_INV_VMAX, ST_IX, ST_OX, T11,
    TS_AX, TS_BA, TS_BB, TS_BX, TS_KINF, TS_L0,
)
from .planar import FAST, fma, rotate
from .strands import POLY_EXP, strand_active, strand_exp_args, strand_passive, strand_tension

from .lane_rows import add_rows, apply_pair_rows, copy_rows, pair_contribution, row

L = LANES


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def span(P: np.ndarray, K: np.ndarray, ra: int, rb: int, ba: int, bb: int, b: int) -> tuple:
    """A two-point element of lane ``b`` from body ``ba`` to body ``bb``: the world levers of its
    two ends (body-frame levers in rows ``ra``, ``ra + 1`` and ``rb``, ``rb + 1`` of P) and the
    vector from end a to end b (``tissue.column_vector``; the strands' origin-insertion vector)."""
    rax, raz = rotate(P[ra * L + b], P[(ra + 1) * L + b], K[(K_C + ba) * L + b], K[(K_S + ba) * L + b])
    rbx, rbz = rotate(P[rb * L + b], P[(rb + 1) * L + b], K[(K_C + bb) * L + b], K[(K_S + bb) * L + b])
    dx = K[(K_Q + 3 * bb) * L + b] + rbx - K[(K_Q + 3 * ba) * L + b] - rax
    dz = K[(K_Q + 3 * bb + 1) * L + b] + rbz - K[(K_Q + 3 * ba + 1) * L + b] - raz
    return rax, raz, rbx, rbz, dx, dz


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def lane_strands(S: np.ndarray, P: np.ndarray, K: np.ndarray, X: np.ndarray, off: np.ndarray) -> None:
    """``strands.apply_strands`` for every lane, into the muscle cache rows (IMC ...) of ``S``,
    from the gathered kinematics ``K``."""
    for i in range(NMC * L):
        S[IMC * L + i] = 0.0
    for k in range(off[OFF_NSTRANDS]):
        r = row(off[OFF_STRANDS] + k * NST)
        bo = row(int(P[(r + ST_BO) * L]))
        bi = row(int(P[(r + ST_BI) * L]))
        g = row(int(P[(r + ST_GROUP) * L]))
        big = 0  # lanes whose f_l exponent leaves the Taylor polynomial's range
        stretched = 0  # lanes beyond the optimal length (a passive force)
        far = 0  # lanes whose exponentials leave the polynomials' range
        for b in range(L):
            rox, roz, rix, riz, dx, dz = span(P, K, r + ST_OX, r + ST_IX, bo, bi, b)
            wo = K[(K_V + 3 * bo + 2) * L + b]
            wi = K[(K_V + 3 * bi + 2) * L + b]
            ddx = K[(K_V + 3 * bi) * L + b] + wi * riz - K[(K_V + 3 * bo) * L + b] - wo * roz
            ddz = K[(K_V + 3 * bi + 1) * L + b] - wi * rix - K[(K_V + 3 * bo + 1) * L + b] + wo * rox
            # abs: the same value (the sum is >= 0), and LLVM then knows sqrt sets no errno
            l3 = math.sqrt(abs(fma(dx, dx, fma(dz, dz, P[(r + ST_DY2) * L + b]))))
            inv_l3 = 1.0 / l3
            l_rel = (l3 + P[(r + ST_EXTRA) * L + b]) * P[(r + ST_INV_L0) * L + b]
            v_rel = fma(dx, ddx, dz * ddz) * inv_l3 * P[(r + ST_INV_VMAX) * L + b]
            x = (l_rel - 1.0) * P[(P_MUS + MP_INV_SK) * L + b]
            big += 0 if x * x < 0.5 else 1
            stretched += 1 if l_rel > 1.0 else 0
            far += 1 if strand_exp_args(l_rel, P[(P_MUS + MP_INV_SK) * L + b],
                                        P[(P_MUS + MP_KPE_E0) * L + b]) >= POLY_EXP else 0
            X[(X_W + 0) * L + b] = rox
            X[(X_W + 1) * L + b] = roz
            X[(X_W + 2) * L + b] = rix
            X[(X_W + 3) * L + b] = riz
            X[(X_W + 4) * L + b] = dx
            X[(X_W + 5) * L + b] = dz
            X[(X_W + 6) * L + b] = inv_l3
            X[(X_W + 7) * L + b] = l_rel
            X[(X_W + 8) * L + b] = v_rel
        # strands.strand_tension in parts, each part only where a lane needs it (the same value)
        if big:
            for b in range(L):
                X[X_F * L + b] = strand_active(
                    X[(X_W + 7) * L + b], X[(X_W + 8) * L + b], K[(K_ACT + g) * L + b],
                    P[(P_MUS + MP_INV_SK) * L + b], P[(P_MUS + MP_FVML) * L + b], P[(P_MUS + MP_INV_FVSH) * L + b],
                    P[(P_MUS + MP_DAMP) * L + b], False, False)
        else:
            for b in range(L):
                X[X_F * L + b] = strand_active(
                    X[(X_W + 7) * L + b], X[(X_W + 8) * L + b], K[(K_ACT + g) * L + b],
                    P[(P_MUS + MP_INV_SK) * L + b], P[(P_MUS + MP_FVML) * L + b], P[(P_MUS + MP_INV_FVSH) * L + b],
                    P[(P_MUS + MP_DAMP) * L + b], False, True)
        if stretched:
            for b in range(L):
                f = X[X_F * L + b]
                l_rel = X[(X_W + 7) * L + b]
                fp = f + strand_passive(l_rel, P[(P_MUS + MP_KPE_E0) * L + b], P[(P_MUS + MP_INV_PE) * L + b],
                                        False)
                X[X_F * L + b] = fp if l_rel > 1.0 else f
        for b in range(L):
            f = X[X_F * L + b]
            X[X_F * L + b] = 0.0 if f < 0.0 else f
        if far:  # the lanes whose exponentials leave the polynomials' range: libm, as one case does
            for b in range(L):
                l_rel = X[(X_W + 7) * L + b]
                if strand_exp_args(l_rel, P[(P_MUS + MP_INV_SK) * L + b], P[(P_MUS + MP_KPE_E0) * L + b]) >= POLY_EXP:
                    X[X_F * L + b] = strand_tension(
                        l_rel, X[(X_W + 8) * L + b], K[(K_ACT + g) * L + b], P[(P_MUS + MP_INV_SK) * L + b],
                        P[(P_MUS + MP_FVML) * L + b], P[(P_MUS + MP_INV_FVSH) * L + b],
                        P[(P_MUS + MP_KPE_E0) * L + b], P[(P_MUS + MP_INV_PE) * L + b], P[(P_MUS + MP_DAMP) * L + b])
        for b in range(L):
            f = X[X_F * L + b] * P[(r + ST_F0) * L + b]
            X[X_F * L + b] = f
            X[(X_W + 9) * L + b] = f * P[(r + ST_ABD) * L + b]
            fs = f * X[(X_W + 6) * L + b]
            pair_contribution(X, b, X[X_W * L + b], X[(X_W + 1) * L + b], X[(X_W + 2) * L + b],
                              X[(X_W + 3) * L + b], fs * X[(X_W + 4) * L + b], fs * X[(X_W + 5) * L + b])
        add_rows(S, IMC + NQ + g, X, X_F, 1)
        add_rows(S, IMC + NQ + NG, X, X_W + 9, 1)
        apply_pair_rows(S, IMC, bo, bi, X)


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def lane_tissue(S: np.ndarray, P: np.ndarray, K: np.ndarray, X: np.ndarray, off: np.ndarray) -> None:
    """``tissue.apply_tissue`` for every lane, from the gathered kinematics ``K``."""
    for k in range(off[OFF_NTISSUE]):
        r = row(off[OFF_TISSUE] + k * NTS)
        ba = row(int(P[(r + TS_BA) * L]))
        bb = row(int(P[(r + TS_BB) * L]))
        kb = row(ITIS + NPRONY * k)
        for b in range(L):
            rax, raz, rbx, rbz, dx, dz = span(P, K, r + TS_AX, r + TS_BX, ba, bb, b)
            length = math.sqrt(dx * dx + dz * dz)
            f = P[(r + TS_KINF) * L + b] * (length - P[(r + TS_L0) * L + b])
            for i in range(NPRONY):
                f += S[(kb + i) * L + b]
            X[X_F * L + b] = f
            pair_contribution(X, b, rax, raz, rbx, rbz, f * dx / length, f * dz / length)
        copy_rows(S, S_OUT + OUT_TISSUE + k, X, X_F, 1)
        apply_pair_rows(S, S_ACC, ba, bb, X)


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def lane_iap(S: np.ndarray, P: np.ndarray, X: np.ndarray) -> None:
    """``iap.apply_iap`` for every lane (pressure on)."""
    for b in range(L):
        rdx, rdz = rotate(P[(P_IAP + IP_DX) * L + b], P[(P_IAP + IP_DZ) * L + b], S[(S_CS + T11) * L + b],
                          S[(S_CS + NB + T11) * L + b])
        rfx, rfz = rotate(P[(P_IAP + IP_FX) * L + b], P[(P_IAP + IP_FZ) * L + b], S[(S_CS + SACRUM) * L + b],
                          S[(S_CS + NB + SACRUM) * L + b])
        dx = S[(IQ + 3 * T11) * L + b] + rdx - S[(IQ + 3 * SACRUM) * L + b] - rfx
        dz = S[(IQ + 3 * T11 + 1) * L + b] + rdz - S[(IQ + 3 * SACRUM + 1) * L + b] - rfz
        h = math.sqrt(dx * dx + dz * dz)
        area = P[(P_IAP + IP_AREA) * L + b]
        volume = area * h - P[(P_IAP + IP_LAMBDA) * L + b] * S[(IMC + NQ + NG) * L + b]
        p = P[(P_IAP + IP_PREF) * L + b] + P[(P_IAP + IP_KV) * L + b] * (P[(P_IAP + IP_VREF) * L + b] - volume)
        S[(S_OUT + OUT_IAP) * L + b] = p
        f = p * area / h
        pair_contribution(X, b, rdx, rdz, rfx, rfz, f * dx, f * dz)
    apply_pair_rows(S, S_ACC, T11, SACRUM, X)


@njit(cache=True, error_model="numpy")
def lane_backrest(S: np.ndarray, P: np.ndarray, back: bool, seat: bool) -> None:
    """``backrest.backrest_force`` for every lane (OUT_BACK_FN, OUT_BACK_FT zero without a
    backrest). A function of its own without fast-math, as the single-case one."""
    for b in range(L):
        fn = 0.0
        ft = 0.0
        if back:
            pan_v = S[DRV_VZ * L + b]
            if seat:
                pan_v += S[(ISEAT + 1) * L + b]
            rx, rz = rotate(P[(P_OPT + OPT_BACK_RX) * L + b], P[(P_OPT + OPT_BACK_RZ) * L + b],
                            S[(S_CS + T11) * L + b], S[(S_CS + NB + T11) * L + b])
            w = S[(S_VP + 3 * T11 + 2) * L + b]
            pen = P[(P_OPT + OPT_BACK_X0) * L + b] + S[DRV_X * L + b] - S[(IQ + 3 * T11) * L + b] - rx
            fn = P[(P_OPT + OPT_BACK_K) * L + b] * pen + P[(P_OPT + OPT_BACK_C) * L + b] * (
                S[DRV_VX * L + b] - S[(S_VP + 3 * T11) * L + b] - w * rz)
            if fn < 0.0:
                fn = 0.0
            slip = (S[(S_VP + 3 * T11 + 1) * L + b] - w * rx - pan_v) / BACK_SLIP_SPEED
            if slip > 1.0:
                slip = 1.0
            elif slip < -1.0:
                slip = -1.0
            ft = -P[(P_OPT + OPT_BACK_MU) * L + b] * fn * slip
            if not pen > 0.0:
                fn = 0.0
                ft = 0.0
            S[(S_ACC + 3 * T11) * L + b] += fn
            S[(S_ACC + 3 * T11 + 1) * L + b] += ft
            S[(S_ACC + 3 * T11 + 2) * L + b] += rz * fn - rx * ft
        S[(S_OUT + OUT_BACK_FN) * L + b] = fn
        S[(S_OUT + OUT_BACK_FT) * L + b] = ft
