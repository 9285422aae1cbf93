"""Passive trunk tissue (Cox): two viscoelastic columns in parallel with the spine.

Each column joins a point of the pelvis and a point of the T11/torso body. Its tension is
    F = k_inf (L - L0) + sum_i f_i,   df_i/dt = k_i dL/dt - beta_i f_i
a generalized Maxwell (Prony) solid: relaxation modulus G(t) = G_inf + sum G_i exp(-beta_i t) of
passive_muscle.csv, turned into axial stiffness k = 3 G A / L of an incompressible column. The
branch forces are states; the integrator advances them exactly for a length change that is linear
over the step.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .layout import (
    NPRONY, OUT_TISSUE, TS_AX, TS_AZ, TS_BA, TS_BB, TS_BETA, TS_BX, TS_BZ, TS_K, TS_KINF, TS_L0,
)
from .planar import apply_pair, cos_sin, rotate


@njit(cache=True, inline="always")
def column_vector(q: np.ndarray, tissue: np.ndarray, k: int, ca: float, sa: float, cb: float,
                  sb: float) -> tuple:
    """World vector from end a to end b of column ``k``, with the world levers of both ends;
    (ca, sa), (cb, sb): cos and sin of the pitch of the bodies at ends a and b."""
    ba = int(tissue[k, TS_BA])
    bb = int(tissue[k, TS_BB])
    rax, raz = rotate(tissue[k, TS_AX], tissue[k, TS_AZ], ca, sa)
    rbx, rbz = rotate(tissue[k, TS_BX], tissue[k, TS_BZ], cb, sb)
    dx = q[3 * bb] + rbx - q[3 * ba] - rax
    dz = q[3 * bb + 1] + rbz - q[3 * ba + 1] - raz
    return dx, dz, rax, raz, rbx, rbz


@njit(cache=True, inline="always")
def apply_tissue(q: np.ndarray, work: np.ndarray, tissue: np.ndarray, branch: np.ndarray,
                 acc: np.ndarray, out: np.ndarray) -> None:
    """Add the columns' forces to ``acc``; ``branch`` holds the Prony forces (NPRONY per column)."""
    nb = work.shape[0] // 2
    for k in range(tissue.shape[0]):
        ba = int(tissue[k, TS_BA])
        bb = int(tissue[k, TS_BB])
        dx, dz, rax, raz, rbx, rbz = column_vector(q, tissue, k, work[ba], work[nb + ba], work[bb],
                                                   work[nb + bb])
        length = math.sqrt(dx * dx + dz * dz)
        f = tissue[k, TS_KINF] * (length - tissue[k, TS_L0])
        for i in range(NPRONY):
            f += branch[NPRONY * k + i]
        out[OUT_TISSUE + k] = f
        fx = f * dx / length
        fz = f * dz / length
        apply_pair(acc, ba, rax, raz, bb, rbx, rbz, fx, fz)


@njit(cache=True, inline="always")
def column_length(q: np.ndarray, tissue: np.ndarray, k: int) -> float:
    """Current length of column ``k`` (m)."""
    ca, sa = cos_sin(q[3 * int(tissue[k, TS_BA]) + 2])
    cb, sb = cos_sin(q[3 * int(tissue[k, TS_BB]) + 2])
    dx, dz, _, _, _, _ = column_vector(q, tissue, k, ca, sa, cb, sb)
    return math.sqrt(dx * dx + dz * dz)


@njit(cache=True)
def column_rates(q: np.ndarray, v: np.ndarray, tissue: np.ndarray, rates: np.ndarray) -> None:
    """Length rates dL/dt of the columns (m/s), for the reference ODE."""
    for k in range(tissue.shape[0]):
        ba = int(tissue[k, TS_BA])
        bb = int(tissue[k, TS_BB])
        ca, sa = cos_sin(q[3 * ba + 2])
        cb, sb = cos_sin(q[3 * bb + 2])
        dx, dz, rax, raz, rbx, rbz = column_vector(q, tissue, k, ca, sa, cb, sb)
        ddx = v[3 * bb] + v[3 * bb + 2] * rbz - v[3 * ba] - v[3 * ba + 2] * raz
        ddz = v[3 * bb + 1] - v[3 * bb + 2] * rbx - v[3 * ba + 1] + v[3 * ba + 2] * rax
        rates[k] = (dx * ddx + dz * ddz) / math.sqrt(dx * dx + dz * dz)


@njit(cache=True)
def prony_factors(tissue: np.ndarray, dt: float, decay: np.ndarray, gain: np.ndarray) -> None:
    """Per-branch factors of the exact step: f <- f decay + gain dL, with decay = exp(-beta dt) and
    gain = k (1 - decay) / (beta dt) (the Maxwell branch driven by a length change linear in t)."""
    for k in range(tissue.shape[0]):
        for i in range(NPRONY):
            b = tissue[k, TS_BETA + i]
            e = math.exp(-b * dt)
            decay[NPRONY * k + i] = e
            gain[NPRONY * k + i] = tissue[k, TS_K + i] * (1.0 - e) / (b * dt)


@njit(cache=True, inline="always")
def update_tissue(q: np.ndarray, tissue: np.ndarray, branch: np.ndarray, lengths: np.ndarray,
                  decay: np.ndarray, gain: np.ndarray) -> None:
    """Advance the Prony branch forces over a step in which each column length went linearly from
    ``lengths`` to its value at ``q`` (exact for that history), and store the new lengths."""
    for k in range(tissue.shape[0]):
        length = column_length(q, tissue, k)
        dl = length - lengths[k]
        for i in range(NPRONY):
            j = NPRONY * k + i
            branch[j] = branch[j] * decay[j] + gain[j] * dl
        lengths[k] = length
