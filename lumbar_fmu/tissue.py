"""Passive trunk tissue (brief section 5): two viscoelastic columns in parallel with the spine.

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

from . import constants as C
from .data import read_table
from .planar import cos_sin, rotate
from .layout import (
    NPRONY, NTS, OUT_TISSUE, SACRUM, T11, TS_AX, TS_AZ, TS_BA, TS_BB, TS_BETA, TS_BX, TS_BZ, TS_K,
    TS_KINF, TS_L0,
)


@njit(cache=True, inline="always")
def column_vector(q, tissue, k, ca, sa, cb, sb):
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
def apply_tissue(q, work, tissue, branch, acc, out):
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
        acc[3 * ba] += fx
        acc[3 * ba + 1] += fz
        acc[3 * ba + 2] += raz * fx - rax * fz
        acc[3 * bb] -= fx
        acc[3 * bb + 1] -= fz
        acc[3 * bb + 2] -= rbz * fx - rbx * fz


@njit(cache=True, inline="always")
def column_length(q, tissue, k):
    """Current length of column ``k`` (m)."""
    ca, sa = cos_sin(q[3 * int(tissue[k, TS_BA]) + 2])
    cb, sb = cos_sin(q[3 * int(tissue[k, TS_BB]) + 2])
    dx, dz, _, _, _, _ = column_vector(q, tissue, k, ca, sa, cb, sb)
    return math.sqrt(dx * dx + dz * dz)


@njit(cache=True)
def column_rates(q, v, tissue, rates):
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
def prony_factors(tissue, dt, decay, gain):
    """Per-branch factors of the exact step: f <- f decay + gain dL, with decay = exp(-beta dt) and
    gain = k (1 - decay) / (beta dt) (the Maxwell branch driven by a length change linear in t)."""
    for k in range(tissue.shape[0]):
        for i in range(NPRONY):
            b = tissue[k, TS_BETA + i]
            e = math.exp(-b * dt)
            decay[NPRONY * k + i] = e
            gain[NPRONY * k + i] = tissue[k, TS_K + i] * (1.0 - e) / (b * dt)


@njit(cache=True, inline="always")
def update_tissue(q, tissue, branch, lengths, decay, gain):
    """Advance the Prony branch forces over a step in which each column length went linearly from
    ``lengths`` to its value at ``q`` (exact for that history), and store the new lengths."""
    for k in range(tissue.shape[0]):
        length = column_length(q, tissue, k)
        dl = length - lengths[k]
        for i in range(NPRONY):
            j = NPRONY * k + i
            branch[j] = branch[j] * decay[j] + gain[j] * dl
        lengths[k] = length


def ogden_shear_modulus() -> float:
    """Initial shear modulus of the one-term Ogden law: mu1 alpha1 / 2 (Pa)."""
    return C.OGDEN_MU1 * C.OGDEN_ALPHA1 / 2.0


def tissue_array(body_cg: np.ndarray, scale: float, pass_stiff_sf: float = C.PASS_STIFF_SF,
                 elr_sf: float = C.ELR_SF) -> np.ndarray:
    """(2, NTS) columns: posterior and anterior, pelvis to T11, at the reference posture."""
    prony = [(float(r["G_Pa"]), float(r["beta_per_s"])) for r in read_table("passive_muscle")]
    out = np.zeros((2, NTS))
    for k, ((a, b), area) in enumerate(((C.TISSUE_POSTERIOR, C.TISSUE_AREA_POSTERIOR),
                                        (C.TISSUE_ANTERIOR, C.TISSUE_AREA_ANTERIOR))):
        pa = np.array(a) * scale
        pb = np.array(b) * scale
        length = float(np.linalg.norm(pb - pa))
        area = area * scale * scale
        out[k, TS_BA] = SACRUM
        out[k, TS_AX:TS_AZ + 1] = pa - body_cg[SACRUM]
        out[k, TS_BB] = T11
        out[k, TS_BX:TS_BZ + 1] = pb - body_cg[T11]
        out[k, TS_L0] = length
        out[k, TS_KINF] = 3.0 * ogden_shear_modulus() * area / length * pass_stiff_sf
        for i, (g, beta) in enumerate(prony):
            out[k, TS_K + i] = 3.0 * g * area / length * pass_stiff_sf * elr_sf
            out[k, TS_BETA + i] = beta
    return out
