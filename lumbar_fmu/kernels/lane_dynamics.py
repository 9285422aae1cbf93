"""The force evaluation of ``dynamics.evaluate`` for LANES cases side by side (``lane_layout``).

The same equations in the same order of operations per case, each loop over the cases innermost
so that LLVM vectorises it: the per-case branches (contact on or off, the joint law's region, the
force-velocity branches, lift-off) are selects. The two functions that leave their polynomials for
libm beyond a bound (``planar.cos_sin``, ``strands.exp_near_zero``) run as their branch-free
polynomials over all lanes, then the rare lanes beyond the bound are computed again by the
single-case function (a scalar loop, taken only when a lane needs it), so that every lane gets
exactly the single-case result. Structure (which bodies a tie, strand or column joins; which parts
the model has) is common to the lanes and read from lane 0.
"""
from __future__ import annotations


import numpy as np
from numba import njit

from seats.elements import bottomed, element_force
from seats.parameters import SP_KIND, SP_MASS

from .joints import axial_force, bending_moment
from .lane_layout import (
    FL_BACK, FL_FULL, FL_IAP, FL_POTTED, FL_SEAT, K_ACT, K_C, K_Q, K_S, K_V, LANES, OFF_CPS,
    OFF_NCPS, OFF_NSTRANDS, OFF_NTIES, OFF_NTISSUE, OFF_TIES, P_IMASS, P_JG, P_JL, P_MASS, P_OPT,
    P_SEAT, S_ACC, S_CS, S_OUT, S_TMP, S_VP, X_A,
)
from .layout import (
    ABDOMEN, CP_CN, CP_CT, CP_KN, CP_KT, CP_RX, CP_RZ, CP_X0, CP_Z0, DRV_VX, DRV_VZ, DRV_X, DRV_Z,
    IACT, IMC, IQ, ISEAT, JG_CA, JG_RLO_X, JG_RLO_Z, JG_RUP_X, JG_RUP_Z, JG_SA, JL_CAX, JL_CB,
    JL_CS, JL_KB, JL_KB0, JL_KC, JL_KS, JL_KT, JL_PHI0, JL_PHIREF, JL_TOE, NB, NCP, NG, NJ, NJG,
    NJL, NQ, NTI, OPT_G, OPT_MU, OPT_POSTURE_C, OPT_POSTURE_K, OPT_TORSO_RX, OPT_TORSO_RZ,
    OUT_BACK_FT, OUT_BOTTOM, OUT_COMPRESSION, OUT_DRIVER_Z, OUT_EABS, OUT_FX, OUT_FZ, OUT_MUSCLE,
    OUT_MY, OUT_PAN_AZ, OUT_PATH_ABDOMEN, OUT_PATH_IAP, OUT_PATH_MUSCLE, OUT_PATH_TISSUE,
    OUT_PATH_TOTAL, OUT_PELVIS_AZ, OUT_SEAT_ACC, OUT_SEAT_FEL, OUT_SEAT_FZ, OUT_SEAT_S, OUT_SEAT_V,
    OUT_STROKE, OUT_TORSO_AZ, SACRUM, T11, TI_BODY, TI_C, TI_D0X, TI_D0Z, TI_K, TI_RX, TI_RZ,
)
from .planar import FAST, rotate

from .lane_elements import lane_backrest, lane_iap, lane_strands, lane_tissue
from .lane_rows import add_rows, copy_rows, lane_cos_sin, row, sub_rows

L = LANES
#: temporaries (rows of S_TMP): the driver's acceleration at the new step (set by the caller),
#: then the pelvis's load before the tissue and the pressure, the tissue's and the pressure's part
#: of it, and the running sums of the load paths
T_DRV_ACC = S_TMP
T_PX, T_PZ, T_TX, T_TZ, T_IX, T_IZ, T_AX, T_AZ, T_MX, T_MZ = range(S_TMP + 6, S_TMP + 16)


@njit(cache=True, fastmath=FAST, error_model="numpy")
def evaluate_lanes(S: np.ndarray, P: np.ndarray, K: np.ndarray, X: np.ndarray, off: np.ndarray,
                   flags: np.ndarray, seats: np.ndarray, recompute: bool) -> None:
    """``dynamics.evaluate`` for every lane: accelerations (S_ACC) and outputs (S_OUT) at the
    lanes' positions (rows IQ) and velocity estimates (rows S_VP), the driver's acceleration in
    row T_DRV_ACC. ``K`` (NK rows) and ``X`` (NX rows): the gathered kinematics and the elements'
    contributions (``lane_layout``). ``seats``: (LANES, NSP), each lane's seat parameters, for the
    seats' scalar kernels."""
    potted = flags[FL_POTTED] != 0
    for bd in range(NB):
        for b in range(L):
            S[(S_ACC + 3 * bd) * L + b] = 0.0
            S[(S_ACC + 3 * bd + 1) * L + b] = -P[(P_MASS + 3 * bd) * L + b] * P[(P_OPT + OPT_G) * L + b]
            S[(S_ACC + 3 * bd + 2) * L + b] = 0.0
        lane_cos_sin(S, IQ + 3 * bd + 2, S_CS + bd, S_CS + NB + bd)
    copy_rows(K, K_Q, S, IQ, NQ)
    copy_rows(K, K_V, S, S_VP, NQ)
    copy_rows(K, K_C, S, S_CS, 2 * NB)
    copy_rows(K, K_ACT, S, IACT, NG)

    for j in range(NJ):
        lo = j
        up = j + 1
        g = P_JG + NJG * j
        w = P_JL + NJL * j
        for b in range(L):
            cl = S[(S_CS + lo) * L + b]
            sl = S[(S_CS + NB + lo) * L + b]
            cu = S[(S_CS + up) * L + b]
            su = S[(S_CS + NB + up) * L + b]
            rlx, rlz = rotate(P[(g + JG_RLO_X) * L + b], P[(g + JG_RLO_Z) * L + b], cl, sl)
            rux, ruz = rotate(P[(g + JG_RUP_X) * L + b], P[(g + JG_RUP_Z) * L + b], cu, su)
            dx = S[(IQ + 3 * up) * L + b] + rux - S[(IQ + 3 * lo) * L + b] - rlx
            dz = S[(IQ + 3 * up + 1) * L + b] + ruz - S[(IQ + 3 * lo + 1) * L + b] - rlz
            ca = P[(g + JG_CA) * L + b]
            sa = P[(g + JG_SA) * L + b]
            cb = cl * ca - sl * sa
            sb = sl * ca + cl * sa
            wl = S[(S_VP + 3 * lo + 2) * L + b]
            wu = S[(S_VP + 3 * up + 2) * L + b]
            ddx = S[(S_VP + 3 * up) * L + b] + wu * ruz - S[(S_VP + 3 * lo) * L + b] - wl * rlz
            ddz = S[(S_VP + 3 * up + 1) * L + b] - wu * rux - S[(S_VP + 3 * lo + 1) * L + b] + wl * rlx
            ux = dx * cb - dz * sb
            uz = dx * sb + dz * cb
            uxd = ddx * cb - ddz * sb - wl * uz
            uzd = ddx * sb + ddz * cb + wl * ux
            delta = -uz
            phi = S[(IQ + 3 * up + 2) * L + b] - S[(IQ + 3 * lo + 2) * L + b] - P[(w + JL_PHI0) * L + b]
            fz = (axial_force(delta, P[(w + JL_KC) * L + b], P[(w + JL_TOE) * L + b], P[(w + JL_KT) * L + b])
                  - P[(w + JL_CAX) * L + b] * uzd)
            fx = P[(w + JL_KS) * L + b] * ux + P[(w + JL_CS) * L + b] * uxd
            my = (bending_moment(phi, P[(w + JL_KB) * L + b], P[(w + JL_KB0) * L + b], P[(w + JL_PHIREF) * L + b])
                  + P[(w + JL_CB) * L + b] * (wu - wl))
            S[(S_OUT + OUT_FZ + j) * L + b] = fz
            S[(S_OUT + OUT_FX + j) * L + b] = fx
            S[(S_OUT + OUT_MY + j) * L + b] = my
            S[(S_OUT + OUT_COMPRESSION + j) * L + b] = delta
            fux = fz * sb - fx * cb
            fuz = fz * cb + fx * sb
            S[(S_ACC + 3 * up) * L + b] += fux
            S[(S_ACC + 3 * up + 1) * L + b] += fuz
            S[(S_ACC + 3 * up + 2) * L + b] += ruz * fux - rux * fuz - my
            S[(S_ACC + 3 * lo) * L + b] -= fux
            S[(S_ACC + 3 * lo + 1) * L + b] -= fuz
            S[(S_ACC + 3 * lo + 2) * L + b] += -(rlz + dz) * fux + (rlx + dx) * fuz + my

    for b in range(L):
        mp = (P[(P_OPT + OPT_POSTURE_K) * L + b] * (S[(IQ + 3 * T11 + 2) * L + b] - S[(IQ + 3 * SACRUM + 2) * L + b])
              + P[(P_OPT + OPT_POSTURE_C) * L + b] * (S[(S_VP + 3 * T11 + 2) * L + b]
                                                     - S[(S_VP + 3 * SACRUM + 2) * L + b]))
        S[(S_ACC + 3 * T11 + 2) * L + b] -= mp
        S[(S_ACC + 3 * SACRUM + 2) * L + b] += mp

    a = ABDOMEN
    for i in range(NJ * L):
        S[(S_OUT + OUT_PATH_ABDOMEN) * L + i] = 0.0
        S[(S_OUT + OUT_PATH_TOTAL) * L + i] = 0.0
    for k in range(off[OFF_NTIES]):
        r = row(off[OFF_TIES] + k * NTI)
        bd = row(int(P[(r + TI_BODY) * L]))
        for b in range(L):
            rx, rz = rotate(P[(r + TI_RX) * L + b], P[(r + TI_RZ) * L + b], K[(K_C + bd) * L + b],
                            K[(K_S + bd) * L + b])
            ex = K[(K_Q + 3 * a) * L + b] - K[(K_Q + 3 * bd) * L + b] - rx - P[(r + TI_D0X) * L + b]
            ez = K[(K_Q + 3 * a + 1) * L + b] - K[(K_Q + 3 * bd + 1) * L + b] - rz - P[(r + TI_D0Z) * L + b]
            w = K[(K_V + 3 * bd + 2) * L + b]
            exd = K[(K_V + 3 * a) * L + b] - K[(K_V + 3 * bd) * L + b] - w * rz
            ezd = K[(K_V + 3 * a + 1) * L + b] - K[(K_V + 3 * bd + 1) * L + b] + w * rx
            kt = P[(r + TI_K) * L + b]
            ct = P[(r + TI_C) * L + b]
            fx = kt * ex + ct * exd
            fz = kt * ez + ct * ezd
            X[X_A * L + b] = fx
            X[(X_A + 1) * L + b] = fz
            X[(X_A + 2) * L + b] = rz * fx - rx * fz
        sub_rows(S, S_ACC + 3 * a, X, X_A, 2)
        add_rows(S, S_ACC + 3 * bd, X, X_A, 3)
        if bd > SACRUM:
            add_rows(S, S_OUT + OUT_PATH_ABDOMEN + bd - 1, X, X_A, 1)
            add_rows(S, S_OUT + OUT_PATH_TOTAL + bd - 1, X, X_A + 1, 1)

    seat = flags[FL_SEAT] != 0
    for b in range(L):
        S[(S_OUT + OUT_SEAT_FZ) * L + b] = 0.0
    if not potted:
        for k in range(off[OFF_NCPS]):
            r = row(off[OFF_CPS] + k * NCP)
            for b in range(L):
                pan_z = S[DRV_Z * L + b]
                pan_v = S[DRV_VZ * L + b]
                if seat:
                    pan_z += S[(ISEAT) * L + b]
                    pan_v += S[(ISEAT + 1) * L + b]
                c = S[(S_CS + SACRUM) * L + b]
                s = S[(S_CS + NB + SACRUM) * L + b]
                w = S[(S_VP + 3 * SACRUM + 2) * L + b]
                rx, rz = rotate(P[(r + CP_RX) * L + b], P[(r + CP_RZ) * L + b], c, s)
                pz = S[(IQ + 3 * SACRUM + 1) * L + b] + rz
                vpz = S[(S_VP + 3 * SACRUM + 1) * L + b] - w * rx
                pen = P[(r + CP_Z0) * L + b] + pan_z - pz
                fn = P[(r + CP_KN) * L + b] * pen + P[(r + CP_CN) * L + b] * (pan_v - vpz)
                if fn < 0.0:
                    fn = 0.0
                px = S[(IQ + 3 * SACRUM) * L + b] + rx
                vpx = S[(S_VP + 3 * SACRUM) * L + b] + w * rz
                ft = -(P[(r + CP_KT) * L + b] * (px - P[(r + CP_X0) * L + b] - S[DRV_X * L + b])
                       + P[(r + CP_CT) * L + b] * (vpx - S[DRV_VX * L + b]))
                lim = P[(P_OPT + OPT_MU) * L + b] * fn
                if ft > lim:
                    ft = lim
                elif ft < -lim:
                    ft = -lim
                if not pen > 0.0:
                    fn = 0.0
                    ft = 0.0
                S[(S_ACC + 3 * SACRUM) * L + b] += ft
                S[(S_ACC + 3 * SACRUM + 1) * L + b] += fn
                S[(S_ACC + 3 * SACRUM + 2) * L + b] += rz * ft - rx * fn
                S[(S_OUT + OUT_SEAT_FZ) * L + b] += fn

    lane_backrest(S, P, flags[FL_BACK] != 0 and not potted, seat)

    if seat:  # the seats' scalar kernels, lane by lane
        for b in range(L):
            drv_acc = S[T_DRV_ACC * L + b]
            sp = seats[b]
            s_pan = S[ISEAT * L + b]
            f_el = element_force(sp, s_pan, S[(ISEAT + 1) * L + b], S[(ISEAT + 2) * L + b])
            m_pan = P[(P_SEAT + SP_MASS) * L + b]
            seat_fz = S[(S_OUT + OUT_SEAT_FZ) * L + b]
            back_ft = S[(S_OUT + OUT_BACK_FT) * L + b]
            g = P[(P_OPT + OPT_G) * L + b]
            a_rel = 0.0
            if int(sp[SP_KIND]) != 0:
                a_rel = (f_el - seat_fz - m_pan * g) / m_pan - drv_acc
                if back_ft != 0.0:
                    a_rel += back_ft / m_pan
            S[(S_OUT + OUT_SEAT_ACC) * L + b] = a_rel
            S[(S_OUT + OUT_SEAT_S) * L + b] = s_pan
            S[(S_OUT + OUT_SEAT_V) * L + b] = S[(ISEAT + 1) * L + b]
            S[(S_OUT + OUT_PAN_AZ) * L + b] = drv_acc + a_rel
            S[(S_OUT + OUT_SEAT_FEL) * L + b] = (f_el if int(sp[SP_KIND]) != 0
                                                 else seat_fz + m_pan * (g + drv_acc) - back_ft)
            S[(S_OUT + OUT_STROKE) * L + b] = S[(ISEAT + 2) * L + b]
            S[(S_OUT + OUT_EABS) * L + b] = S[(ISEAT + 3) * L + b]
            S[(S_OUT + OUT_BOTTOM) * L + b] = bottomed(sp, s_pan)
    else:
        for b in range(L):
            S[(S_OUT + OUT_PAN_AZ) * L + b] = S[T_DRV_ACC * L + b]

    full = flags[FL_FULL] != 0
    if full:
        if off[OFF_NSTRANDS] > 0:
            if recompute:
                lane_strands(S, P, K, X, off)
            for i in range(NQ * L):
                S[S_ACC * L + i] += S[IMC * L + i]
            for i in range(NG * L):
                S[(S_OUT + OUT_MUSCLE) * L + i] = S[(IMC + NQ) * L + i]
        # the pelvis's load before the tissue and the pressure
        for b in range(L):
            S[T_PX * L + b] = S[(S_ACC + 3 * SACRUM) * L + b]
            S[T_PZ * L + b] = S[(S_ACC + 3 * SACRUM + 1) * L + b]
        if off[OFF_NTISSUE] > 0:
            lane_tissue(S, P, K, X, off)
        for b in range(L):
            S[T_TX * L + b] = S[T_PX * L + b] - S[(S_ACC + 3 * SACRUM) * L + b]
            S[T_TZ * L + b] = S[T_PZ * L + b] - S[(S_ACC + 3 * SACRUM + 1) * L + b]
        if flags[FL_IAP] != 0:
            lane_iap(S, P, X)
        for b in range(L):
            S[T_IX * L + b] = S[T_PX * L + b] - S[T_TX * L + b] - S[(S_ACC + 3 * SACRUM) * L + b]
            S[T_IZ * L + b] = S[T_PZ * L + b] - S[T_TZ * L + b] - S[(S_ACC + 3 * SACRUM + 1) * L + b]

    # load paths, top down (as dynamics.evaluate); the running sums in T_AX ... T_MZ
    for b in range(L):
        S[T_AX * L + b] = 0.0
        S[T_AZ * L + b] = 0.0
        S[T_MX * L + b] = 0.0
        S[T_MZ * L + b] = 0.0
    for kk in range(NJ):
        j = NJ - 1 - kk
        g = P_JG + NJG * j
        for b in range(L):
            cl = S[(S_CS + j) * L + b]
            sl = S[(S_CS + NB + j) * L + b]
            ca = P[(g + JG_CA) * L + b]
            sa = P[(g + JG_SA) * L + b]
            cb = cl * ca - sl * sa
            sb = sl * ca + cl * sa
            ax = S[T_AX * L + b] + S[(S_OUT + OUT_PATH_ABDOMEN + j) * L + b]
            az = S[T_AZ * L + b] + S[(S_OUT + OUT_PATH_TOTAL + j) * L + b]
            S[T_AX * L + b] = ax
            S[T_AZ * L + b] = az
            path = ax * sb + az * cb
            S[(S_OUT + OUT_PATH_ABDOMEN + j) * L + b] = path
            path += S[(S_OUT + OUT_FZ + j) * L + b]
            if full:
                mx = S[T_MX * L + b] + S[(IMC + 3 * j + 3) * L + b]
                mz = S[T_MZ * L + b] + S[(IMC + 3 * j + 4) * L + b]
                S[T_MX * L + b] = mx
                S[T_MZ * L + b] = mz
                pm = mx * sb + mz * cb
                pt = S[T_TX * L + b] * sb + S[T_TZ * L + b] * cb
                pi = S[T_IX * L + b] * sb + S[T_IZ * L + b] * cb
                S[(S_OUT + OUT_PATH_MUSCLE + j) * L + b] = pm
                S[(S_OUT + OUT_PATH_TISSUE + j) * L + b] = pt
                S[(S_OUT + OUT_PATH_IAP + j) * L + b] = pi
                path += pm + pt + pi
            else:
                S[(S_OUT + OUT_PATH_MUSCLE + j) * L + b] = 0.0
                S[(S_OUT + OUT_PATH_TISSUE + j) * L + b] = 0.0
                S[(S_OUT + OUT_PATH_IAP + j) * L + b] = 0.0
            S[(S_OUT + OUT_PATH_TOTAL + j) * L + b] = path

    for i in range(NQ * L):
        S[S_ACC * L + i] *= P[P_IMASS * L + i]
    if potted:
        for b in range(L):
            S[(S_ACC + 3 * SACRUM + 1) * L + b] = S[T_DRV_ACC * L + b]
    for b in range(L):
        rx, rz = rotate(P[(P_OPT + OPT_TORSO_RX) * L + b], P[(P_OPT + OPT_TORSO_RZ) * L + b],
                        S[(S_CS + T11) * L + b], S[(S_CS + NB + T11) * L + b])
        w = S[(S_VP + 3 * T11 + 2) * L + b]
        S[(S_OUT + OUT_TORSO_AZ) * L + b] = (S[(S_ACC + 3 * T11 + 1) * L + b] - S[(S_ACC + 3 * T11 + 2) * L + b] * rx
                                             - w * w * rz)
        S[(S_OUT + OUT_PELVIS_AZ) * L + b] = S[(S_ACC + 3 * SACRUM + 1) * L + b]
        S[(S_OUT + OUT_DRIVER_Z) * L + b] = S[DRV_Z * L + b]
