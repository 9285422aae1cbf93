"""``integrator.advance`` for LANES cases side by side (``lane_layout``): the same velocity-Verlet
step, first-order states, DRIz oscillator, running peaks and valid-range check per case, each loop
over the cases innermost (vectorised by LLVM).

Every lane runs from its own state at t = 0 for its own number of steps (``S_END``) on its own
input. A lane that leaves the valid range, or reaches its last step, is retired: its state is
copied to S_FIN (with the step it left the range at in S_STATUS) and the lane is parked at its
state at rest with zero input, so that it costs nothing but its share of the vector. The block
returns when every lane is retired.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from seats.elements import drift_values, kick_value

from ..parameters.constants import MUSCLE_UPDATE_EVERY
from .lane_dynamics import T_DRV_ACC, evaluate_lanes
from .lane_rows import copy_rows, lane_cos_sin, row
from .lane_layout import (
    FL_CONTROL, FL_FULL, FL_POTTED, FL_SEAT, LANES, NCORE, OFF_DECAY, OFF_GAIN, OFF_NSTRANDS,
    OFF_NTISSUE, OFF_TISSUE, P_AREA, P_FACTORS, P_IMASS, P_MUS, P_OPT, S_ACC, S_DONE, S_END, S_FIN,
    S_OUT, S_REST, S_STATUS, S_TMP, S_TRACK, S_VP, X_W,
)
from .layout import (
    DRV_VX, DRV_VZ, DRV_X, DRV_Z, IACT, ICTL, IDRI, IQ, ISEAT, ISTEP, ITIS, ITIS_L, IV, J_T12L1, L1,
    MP_CTL_LUMBAR, MP_CTL_TORSO, MP_U, NG, NJ, NLAG, NPRONY, NQ, NTS, OPT_CTL_KD, OPT_CTL_KP,
    OPT_DOSE_END, OPT_MAX_ACCELERATION, OPT_MAX_DEFORMATION, OPT_MIN_IAP, OPT_SACRUM_Z0, OUT_BOTTOM,
    OUT_COMPRESSION, OUT_CTL_LUMBAR, OUT_CTL_TORSO, OUT_DRI_X, OUT_ENERGY, OUT_FX, OUT_FZ, OUT_IAP,
    OUT_MY, OUT_PAN_AZ, OUT_PELVIS_AZ, OUT_SEAT_ACC, OUT_SEAT_FEL, OUT_TORSO_AZ, SACRUM, T11,
    TR_BOTTOM, TR_DOSE6, TR_DOSE_PEAK, TR_DRI_XMAX, TR_ENERGY, TR_ENERGY_AT_PEAK, TR_FZ_REST,
    TR_MAX_COMPRESSION, TR_MAX_FX, TR_MAX_MY, TR_MIN_FX, TR_MIN_FZ, TR_MIN_IAP, TR_MIN_MY,
    TR_PEAK_FX, TR_PEAK_FZ, TR_PEAK_IAP, TR_PEAK_MY, TR_PELVIS_AZ, TR_SEAT_FEL, TR_TORSO_AZ,
    TR_T_FX, TR_T_FZ, TR_T_MY, TR_T_TORSO, TS_AX, TS_AZ, TS_BA, TS_BB, TS_BX, TS_BZ,
)
from .planar import rotate

L = LANES
# the integrator's temporaries (rows of S_TMP after the driver's acceleration)
T_FZ_OLD, T_VZ_OLD, T_PAN_OLD, T_SEAT_VH = range(S_TMP + 1, S_TMP + 5)


@njit(cache=True, inline="always", error_model="numpy")
def _keep_max(S: np.ndarray, row: int, b: int, x: float) -> None:
    cur = S[row * L + b]
    S[row * L + b] = x if x > cur else cur


@njit(cache=True, inline="always", error_model="numpy")
def _keep_min(S: np.ndarray, row: int, b: int, x: float) -> None:
    cur = S[row * L + b]
    S[row * L + b] = x if x < cur else cur


@njit(cache=True, inline="always", error_model="numpy")
def _keep_if(S: np.ndarray, row: int, b: int, x: float, take: bool) -> None:
    S[row * L + b] = x if take else S[row * L + b]


@njit(cache=True, inline="always", error_model="numpy")
def _signed_peak(S: np.ndarray, b: int, x: float, t: float, i_peak: int, i_t: int, i_max: int,
                 i_min: int) -> None:
    """``integrator._signed_peaks`` on the track rows of lane ``b``."""
    big = abs(x) > abs(S[(S_TRACK + i_peak) * L + b])
    _keep_if(S, S_TRACK + i_peak, b, x, big)
    _keep_if(S, S_TRACK + i_t, b, t, big)
    _keep_max(S, S_TRACK + i_max, b, x)
    _keep_min(S, S_TRACK + i_min, b, x)


@njit(cache=True, inline="always", error_model="numpy")
def track_lanes(S: np.ndarray, P: np.ndarray, t: float) -> None:
    """``integrator.track_update`` for every lane at time ``t``; the energy is the lane's
    OUT_ENERGY, the DRI compression its OUT_DRI_X. (Every loop over the joints reads and writes
    rows at fixed distances from each other: the energy at T12/L1's peak is taken first.)"""
    for b in range(L):
        higher = S[(S_OUT + OUT_FZ + J_T12L1) * L + b] > S[(S_TRACK + TR_PEAK_FZ + J_T12L1) * L + b]
        _keep_if(S, S_TRACK + TR_ENERGY_AT_PEAK, b, S[(S_OUT + OUT_ENERGY) * L + b], higher)
    for j in range(NJ):
        for b in range(L):
            fz = S[(S_OUT + OUT_FZ + j) * L + b]
            stress = (fz - S[(S_TRACK + TR_FZ_REST + j) * L + b]) / P[(P_AREA + j) * L + b] * 1e-6
            peak = S[(S_TRACK + TR_DOSE_PEAK + j) * L + b]
            closes = (not stress > peak) and peak > 0.0 and stress <= P[(P_OPT + OPT_DOSE_END) * L + b] * peak
            S[(S_TRACK + TR_DOSE_PEAK + j) * L + b] = stress if stress > peak else (0.0 if closes else peak)
            d6 = S[(S_TRACK + TR_DOSE6 + j) * L + b]
            S[(S_TRACK + TR_DOSE6 + j) * L + b] = d6 + peak ** 6 if closes else d6
            higher = fz > S[(S_TRACK + TR_PEAK_FZ + j) * L + b]
            _keep_if(S, S_TRACK + TR_PEAK_FZ + j, b, fz, higher)
            _keep_if(S, S_TRACK + TR_T_FZ + j, b, t, higher)
            _keep_min(S, S_TRACK + TR_MIN_FZ + j, b, fz)
            _signed_peak(S, b, S[(S_OUT + OUT_FX + j) * L + b], t, TR_PEAK_FX + j, TR_T_FX + j, TR_MAX_FX + j,
                         TR_MIN_FX + j)
            _signed_peak(S, b, S[(S_OUT + OUT_MY + j) * L + b], t, TR_PEAK_MY + j, TR_T_MY + j, TR_MAX_MY + j,
                         TR_MIN_MY + j)
            _keep_max(S, S_TRACK + TR_MAX_COMPRESSION + j, b, S[(S_OUT + OUT_COMPRESSION + j) * L + b])
    for b in range(L):
        _keep_max(S, S_TRACK + TR_DRI_XMAX, b, S[(S_OUT + OUT_DRI_X) * L + b])
        _keep_max(S, S_TRACK + TR_SEAT_FEL, b, S[(S_OUT + OUT_SEAT_FEL) * L + b])
        _keep_max(S, S_TRACK + TR_BOTTOM, b, S[(S_OUT + OUT_BOTTOM) * L + b])
        a = S[(S_OUT + OUT_TORSO_AZ) * L + b]
        big = abs(a) > abs(S[(S_TRACK + TR_TORSO_AZ) * L + b])
        _keep_if(S, S_TRACK + TR_TORSO_AZ, b, a, big)
        _keep_if(S, S_TRACK + TR_T_TORSO, b, t, big)
        a = S[(S_OUT + OUT_PELVIS_AZ) * L + b]
        _keep_if(S, S_TRACK + TR_PELVIS_AZ, b, a, abs(a) > abs(S[(S_TRACK + TR_PELVIS_AZ) * L + b]))
        _keep_max(S, S_TRACK + TR_PEAK_IAP, b, S[(S_OUT + OUT_IAP) * L + b])
        _keep_min(S, S_TRACK + TR_MIN_IAP, b, S[(S_OUT + OUT_IAP) * L + b])
        S[(S_TRACK + TR_ENERGY) * L + b] = S[(S_OUT + OUT_ENERGY) * L + b]


@njit(cache=True, inline="always", error_model="numpy")
def lane_out_of_range(S: np.ndarray, P: np.ndarray, b: int, full: bool) -> bool:
    """``integrator.out_of_range`` for lane ``b``."""
    a = P[(P_OPT + OPT_MAX_ACCELERATION) * L + b]
    lim = P[(P_OPT + OPT_MAX_DEFORMATION) * L + b]
    ok = (abs(S[(S_OUT + OUT_TORSO_AZ) * L + b]) <= a) & (abs(S[(S_OUT + OUT_PELVIS_AZ) * L + b]) <= a)
    for j in range(NJ):
        ok &= abs(S[(S_OUT + OUT_COMPRESSION + j) * L + b]) <= lim
    return not (ok and (not full or S[(S_OUT + OUT_IAP) * L + b] >= P[(P_OPT + OPT_MIN_IAP) * L + b]))


@njit(cache=True, inline="always", error_model="numpy")
def _retire(S: np.ndarray, b: int) -> None:
    """Keep lane ``b``'s state in S_FIN and park the lane at its state at rest."""
    for r in range(NCORE):
        S[(S_FIN + r) * L + b] = S[r * L + b]
        S[r * L + b] = S[(S_REST + r) * L + b]
    S[S_DONE * L + b] = 1.0


@njit(cache=True, inline="always", error_model="numpy")
def _column_lengths(S: np.ndarray, P: np.ndarray, X: np.ndarray, off: np.ndarray) -> None:
    """``integrator.advance_first_order``'s tissue part for every lane: each column's new length
    (``tissue.column_length``) drives its Prony branches (``tissue.update_tissue``). The rows of
    the column's bodies are copied into ``X`` first: no loop reads rows of S it does not write at
    distances known when it compiles (``lane_layout``)."""
    for k in range(off[OFF_NTISSUE]):
        r = row(off[OFF_TISSUE] + k * NTS)
        ba = row(int(P[(r + TS_BA) * L]))
        bb = row(int(P[(r + TS_BB) * L]))
        copy_rows(X, X_W, S, IQ + 3 * ba, 3)
        copy_rows(X, X_W + 3, S, IQ + 3 * bb, 3)
        copy_rows(X, X_W + 6, S, ITIS_L + k, 1)
        lane_cos_sin(X, X_W + 2, X_W + 7, X_W + 8)
        lane_cos_sin(X, X_W + 5, X_W + 9, X_W + 10)
        for b in range(L):
            rax, raz = rotate(P[(r + TS_AX) * L + b], P[(r + TS_AZ) * L + b], X[(X_W + 7) * L + b],
                              X[(X_W + 8) * L + b])
            rbx, rbz = rotate(P[(r + TS_BX) * L + b], P[(r + TS_BZ) * L + b], X[(X_W + 9) * L + b],
                              X[(X_W + 10) * L + b])
            dx = X[(X_W + 3) * L + b] + rbx - X[X_W * L + b] - rax
            dz = X[(X_W + 4) * L + b] + rbz - X[(X_W + 1) * L + b] - raz
            length = math.sqrt(dx * dx + dz * dz)
            X[(X_W + 11) * L + b] = length
            X[(X_W + 12) * L + b] = length - X[(X_W + 6) * L + b]
        for i in range(NPRONY):
            jb = row(NPRONY * k + i)
            rd = row(off[OFF_DECAY] + jb)
            rg = row(off[OFF_GAIN] + jb)
            for b in range(L):
                S[(ITIS + jb) * L + b] = (S[(ITIS + jb) * L + b] * P[rd * L + b]
                                          + P[rg * L + b] * X[(X_W + 12) * L + b])
        copy_rows(S, ITIS_L + k, X, X_W + 11, 1)


@njit(cache=True, error_model="numpy", nogil=True)
def advance_lanes(S: np.ndarray, P: np.ndarray, K: np.ndarray, X: np.ndarray, off: np.ndarray,
                  flags: np.ndarray, seats: np.ndarray, ain: np.ndarray, dt: float, n: int, dri_w: float,
                  dri_z: float) -> None:
    """Advance the block's lanes from their states at t = 0 (rows 0 ... NCORE of ``S``, primed
    as ``integrator.start_state`` leaves them) by up to ``n`` steps of ``dt`` (s), lane ``b`` by
    S_END of its own, ``ain[(2 k + c) L + b]`` its kinematic input at ``k dt`` (c = 0: az, 1: ax,
    m/s^2; k = 0 ... n). On return every lane's last state is in S_FIN, and S_STATUS holds 0, or
    the 1-based step at which the lane left the valid range (``integrator.out_of_range``).
    ``K``, ``X``: NK and NX rows of scratch (``lane_layout``).
    Without the GIL, as ``integrator.advance``."""
    two_zw = 2.0 * dri_z * dri_w
    w2 = dri_w * dri_w
    h = 0.5 * dt
    full = flags[FL_FULL] != 0
    seat = flags[FL_SEAT] != 0
    potted = flags[FL_POTTED] != 0
    control = full and flags[FL_CONTROL] != 0
    strands = full and off[OFF_NSTRANDS] > 0
    for r in range(NCORE):
        for b in range(L):
            S[(S_REST + r) * L + b] = S[r * L + b]
    left = 0
    for b in range(L):
        S[S_STATUS * L + b] = 0.0
        S[S_DONE * L + b] = 0.0
        if S[S_END * L + b] <= 0.0:
            _retire(S, b)
        else:
            left += 1
    for k in range(n):
        if left == 0:
            break
        for i in range(NQ * L):  # kick + drift of the bodies; S_VP: the dampers' velocity estimate
            a = S[S_ACC * L + i]
            vh = S[IV * L + i] + h * a
            S[S_VP * L + i] = vh + h * a
            S[IV * L + i] = vh
            S[IQ * L + i] += dt * vh
        for b in range(L):
            S[T_FZ_OLD * L + b] = S[(S_OUT + OUT_FZ + J_T12L1) * L + b]
            S[T_VZ_OLD * L + b] = S[DRV_VZ * L + b]
            S[T_PAN_OLD * L + b] = S[(S_OUT + OUT_PAN_AZ) * L + b]
            a0z = ain[(2 * k) * L + b]
            a1z = ain[(2 * k + 2) * L + b]
            S[DRV_VZ * L + b] += h * a0z
            S[DRV_VX * L + b] += h * ain[(2 * k + 1) * L + b]
            S[DRV_Z * L + b] += dt * S[DRV_VZ * L + b]
            S[DRV_X * L + b] += dt * S[DRV_VX * L + b]
            S[DRV_VZ * L + b] += h * a1z
            S[DRV_VX * L + b] += h * ain[(2 * k + 3) * L + b]
            S[T_DRV_ACC * L + b] = a1z
            if potted:
                S[(IQ + 3 * SACRUM + 1) * L + b] = P[(P_OPT + OPT_SACRUM_Z0) * L + b] + S[DRV_Z * L + b]
                S[(IV + 3 * SACRUM + 1) * L + b] = S[DRV_VZ * L + b]
        if seat:
            for b in range(L):
                (S[ISEAT * L + b], S[(ISEAT + 1) * L + b], S[(ISEAT + 2) * L + b], S[(ISEAT + 3) * L + b],
                 S[T_SEAT_VH * L + b]) = drift_values(seats[b], S[ISEAT * L + b], S[(ISEAT + 1) * L + b],
                                                      S[(ISEAT + 2) * L + b], S[(ISEAT + 3) * L + b],
                                                      S[(S_OUT + OUT_SEAT_ACC) * L + b], dt)
        if full:
            if control:  # posture.advance_control, every lane
                for b in range(L):
                    kp = P[(P_OPT + OPT_CTL_KP) * L + b]
                    kd = P[(P_OPT + OPT_CTL_KD) * L + b]
                    e_lag = P[(P_FACTORS + 2) * L + b]
                    m0 = kp * (S[(IQ + 3 * T11 + 2) * L + b] - S[(ICTL + 2 * NLAG) * L + b]) + kd * S[
                        (S_VP + 3 * T11 + 2) * L + b]
                    m1 = (kp * (S[(IQ + 3 * L1 + 2) * L + b] - S[(IQ + 3 * SACRUM + 2) * L + b]
                                - S[(ICTL + 2 * NLAG + 1) * L + b])
                          + kd * (S[(S_VP + 3 * L1 + 2) * L + b] - S[(S_VP + 3 * SACRUM + 2) * L + b]))
                    for i in range(NLAG):
                        c0 = m0 + (S[(ICTL + i) * L + b] - m0) * e_lag
                        S[(ICTL + i) * L + b] = c0
                        m0 = c0
                        c1 = m1 + (S[(ICTL + NLAG + i) * L + b] - m1) * e_lag
                        S[(ICTL + NLAG + i) * L + b] = c1
                        m1 = c1
                    S[(S_OUT + OUT_CTL_TORSO) * L + b] = m0
                    S[(S_OUT + OUT_CTL_LUMBAR) * L + b] = m1
            if strands:  # activations toward their targets (integrator.advance_first_order)
                copy_rows(X, X_W, S, ICTL + NLAG - 1, 1)
                copy_rows(X, X_W + 1, S, ICTL + 2 * NLAG - 1, 1)
                for g in range(NG):
                    for b in range(L):
                        u = P[(P_MUS + MP_U + g) * L + b]
                        if control:
                            u += (P[(P_MUS + MP_CTL_TORSO + g) * L + b] * X[X_W * L + b]
                                  + P[(P_MUS + MP_CTL_LUMBAR + g) * L + b] * X[(X_W + 1) * L + b])
                            u = 0.0 if u < 0.0 else (1.0 if u > 1.0 else u)
                        act = S[(IACT + g) * L + b]
                        e = P[P_FACTORS * L + b] if u > act else P[(P_FACTORS + 1) * L + b]
                        S[(IACT + g) * L + b] = u + (act - u) * e
            _column_lengths(S, P, X, off)
        for i in range(NQ * L):
            if P[P_IMASS * L + i] == 0.0:
                S[S_VP * L + i] = S[IV * L + i]
        step = S[ISTEP * L] + 1.0
        recompute = step >= MUSCLE_UPDATE_EVERY
        if recompute:
            step = 0.0
        for b in range(L):
            S[ISTEP * L + b] = step
        evaluate_lanes(S, P, K, X, off, flags, seats, recompute)
        for i in range(NQ * L):
            if P[P_IMASS * L + i] != 0.0:
                S[IV * L + i] += h * S[S_ACC * L + i]
        if seat:
            for b in range(L):
                S[(ISEAT + 1) * L + b] = kick_value(S[T_SEAT_VH * L + b], S[(S_OUT + OUT_SEAT_ACC) * L + b], dt)
        t = (k + 1) * dt
        for b in range(L):  # the DRIz oscillator on the pan's acceleration, the work of T12/L1's load
            xa = S[T_PAN_OLD * L + b] - two_zw * S[(IDRI + 1) * L + b] - w2 * S[IDRI * L + b]
            S[(IDRI + 1) * L + b] += h * xa
            S[IDRI * L + b] += dt * S[(IDRI + 1) * L + b]
            xa = S[(S_OUT + OUT_PAN_AZ) * L + b] - two_zw * (S[(IDRI + 1) * L + b] + h * xa) - w2 * S[IDRI * L + b]
            S[(IDRI + 1) * L + b] += h * xa
            S[(S_OUT + OUT_ENERGY) * L + b] = S[(S_TRACK + TR_ENERGY) * L + b] + h * (
                S[T_FZ_OLD * L + b] * S[T_VZ_OLD * L + b]
                + S[(S_OUT + OUT_FZ + J_T12L1) * L + b] * S[DRV_VZ * L + b])
            S[(S_OUT + OUT_DRI_X) * L + b] = S[IDRI * L + b]
        track_lanes(S, P, t)
        ending = 0
        for b in range(L):
            bad = lane_out_of_range(S, P, b, full)
            ending += 1 if (bad or k + 1 >= S[S_END * L + b]) and S[S_DONE * L + b] == 0.0 else 0
        if ending:
            for b in range(L):
                if S[S_DONE * L + b] == 0.0:
                    if lane_out_of_range(S, P, b, full):
                        S[S_STATUS * L + b] = k + 1
                        _retire(S, b)
                        left -= 1
                    elif k + 1 >= S[S_END * L + b]:
                        _retire(S, b)
                        left -= 1
    for b in range(L):  # lanes still running after n steps (their END beyond n)
        if S[S_DONE * L + b] == 0.0:
            _retire(S, b)
