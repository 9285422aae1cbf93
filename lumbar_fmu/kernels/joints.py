"""The intervertebral joint laws (Cox) and joint kinematics, as inlined Numba kernels.

Axial: nonlinear compression (a toe, then linear), tension linear and softer. Bending: linear, or
the L5/S1 law after Adams (stiffening from a neutral zone). Each law comes with its strain energy
for the conservation checks. ``joint_gap`` gives the joint's levers, gap and frame.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from .layout import JG_CA, JG_RLO_X, JG_RLO_Z, JG_RUP_X, JG_RUP_Z, JG_SA
from .planar import rotate


@njit(cache=True, inline="always")
def axial_force(delta: float, kc: float, toe: float, kt: float) -> float:
    """Elastic axial force (N, compression positive) at compression ``delta`` (m).

    Tension (delta < 0): linear, stiffness ``kt``. Compression: a toe over ``toe`` metres in which the
    tangent stiffness ramps linearly from ``kt`` to ``kc``, then linear with stiffness ``kc``. C1.
    """
    if delta <= 0.0:
        return kt * delta
    if delta < toe:
        return kt * delta + 0.5 * (kc - kt) * delta * delta / toe
    return kc * delta - 0.5 * (kc - kt) * toe


@njit(cache=True, inline="always")
def axial_energy(delta: float, kc: float, toe: float, kt: float) -> float:
    """Strain energy (J) of ``axial_force`` at compression ``delta``."""
    if delta <= 0.0:
        return 0.5 * kt * delta * delta
    if delta < toe:
        return 0.5 * kt * delta * delta + (kc - kt) * delta ** 3 / (6.0 * toe)
    e_toe = 0.5 * kt * toe * toe + (kc - kt) * toe * toe / 6.0
    f_toe = kc * toe - 0.5 * (kc - kt) * toe
    d = delta - toe
    return e_toe + f_toe * d + 0.5 * kc * d * d


@njit(cache=True, inline="always")
def bending_moment(phi: float, kb: float, kb0: float, phiref: float) -> float:
    """Elastic flexion moment (N m) at relative pitch ``phi`` (rad, flexion positive).

    Linear with stiffness ``kb`` when ``phiref`` <= 0; otherwise the L5/S1 law
    k0 phi + (kb - k0) phi^3 / (3 phiref^2), whose tangent stiffness reaches ``kb`` at ``phiref``.
    """
    if phiref <= 0.0:
        return kb * phi
    return kb0 * phi + (kb - kb0) * phi * phi * phi / (3.0 * phiref * phiref)


@njit(cache=True, inline="always")
def bending_energy(phi: float, kb: float, kb0: float, phiref: float) -> float:
    """Strain energy (J) of ``bending_moment``."""
    if phiref <= 0.0:
        return 0.5 * kb * phi * phi
    return 0.5 * kb0 * phi * phi + (kb - kb0) * phi ** 4 / (12.0 * phiref * phiref)


@njit(cache=True, inline="always")
def joint_axis(jg: np.ndarray, j: int, cl: float, sl: float) -> tuple[float, float]:
    """(cb, sb): cos and sin of the lower body's pitch plus joint ``j``'s tilt alpha, for a lower
    body of pitch cos ``cl``, sin ``sl``. The joint's axial direction in the world is (sb, cb)."""
    return cl * jg[j, JG_CA] - sl * jg[j, JG_SA], sl * jg[j, JG_CA] + cl * jg[j, JG_SA]


@njit(cache=True, inline="always")
def joint_gap(q: np.ndarray, jg: np.ndarray, j: int, cl: float, sl: float, cu: float, su: float
    ) -> tuple:
    """World levers of joint ``j`` on its lower and upper bodies, the gap between the two joint
    points, and the joint frame (cos, sin of lower pitch + alpha)."""
    lo = j
    up = j + 1
    rlx, rlz = rotate(jg[j, JG_RLO_X], jg[j, JG_RLO_Z], cl, sl)
    rux, ruz = rotate(jg[j, JG_RUP_X], jg[j, JG_RUP_Z], cu, su)
    dx = q[3 * up] + rux - q[3 * lo] - rlx
    dz = q[3 * up + 1] + ruz - q[3 * lo + 1] - rlz
    cb, sb = joint_axis(jg, j, cl, sl)
    return rlx, rlz, rux, ruz, dx, dz, cb, sb
