"""Seat element kernels (Numba, scalar and flat arrays): the force between floor and pan.

Sign conventions: ``s`` is the pan's displacement relative to the floor (m, up positive; the seat
compresses when s < 0), ``v`` its rate; the element force is the upward force on the pan (N).
``p`` is the stroking seat's plastic stroke (m, down positive, never decreasing).

The seat's state (``ST_*``): pan displacement s and rate v relative to the floor, plastic stroke p,
absorbed energy. ``pan_drift`` and ``pan_kick`` are the two halves of the velocity-Verlet step of
that state, the one integrator of the seat DOF: the seat alone (``alone.py``) and the occupant's
coupled solve (``lumbar_fmu.kernels.integrator``) both step the pan with them.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .parameters import (
    CUSHION, SP_AREA, SP_C, SP_E, SP_EPSB, SP_EPSD, SP_K, SP_KB, SP_KIND, SP_LIMIT, SP_LOWER,
    SP_NEXP, SP_STOP_C, SP_STOP_K, SP_STROKE, SP_THICK, SP_UPPER, STROKING, SUSPENSION,
)

ST_S, ST_V, ST_P, ST_E = range(4)
NSTATE = 4


@njit(cache=True, inline="always")
def foam_stress(eps: float, e: float, eps_d: float, n: float) -> float:
    """Compressive stress (Pa) of the cushion foam at strain ``eps`` (compression positive):
    linear in tension, E eps (1 + (eps/eps_d)^n) in compression (stiffening toward densification)."""
    if eps <= 0.0:
        return e * eps
    return e * eps * (1.0 + (eps / eps_d) ** n)


@njit(cache=True, inline="always")
def element_force(sp: np.ndarray, s: float, v: float, p: float) -> float:
    """Upward force (N) of the seat element on the pan; 0 for the rigid seat."""
    kind = int(sp[SP_KIND])
    if kind == CUSHION:
        h = sp[SP_THICK]
        x = -s
        eps_b = sp[SP_EPSB]
        eps = x / h
        if eps < eps_b:
            f = sp[SP_AREA] * foam_stress(eps, sp[SP_E], sp[SP_EPSD], sp[SP_NEXP])
        else:
            # fully densified: the occupant bears on the pan through the bottomed foam (finite)
            f = (sp[SP_AREA] * foam_stress(eps_b, sp[SP_E], sp[SP_EPSD], sp[SP_NEXP])
                 + sp[SP_KB] * (x - eps_b * h))
        return f - sp[SP_C] * v
    if kind == STROKING:
        delta = -s
        f = sp[SP_K] * (delta - p)
        if f > sp[SP_LIMIT]:
            f = sp[SP_LIMIT]
        if delta > sp[SP_STROKE]:
            f += sp[SP_STOP_K] * (delta - sp[SP_STROKE]) - sp[SP_STOP_C] * v
        return f
    if kind == SUSPENSION:
        f = -sp[SP_K] * s - sp[SP_C] * v
        if s < sp[SP_LOWER]:
            f += sp[SP_STOP_K] * (sp[SP_LOWER] - s) - sp[SP_STOP_C] * v
        elif s > sp[SP_UPPER]:
            f -= sp[SP_STOP_K] * (s - sp[SP_UPPER]) + sp[SP_STOP_C] * v
        return f
    return 0.0


@njit(cache=True, inline="always")
def stroke_update(sp: np.ndarray, s: float, p: float) -> tuple[float, float]:
    """Return mapping of the stroking seat's absorber after a step to displacement ``s``: the new
    plastic stroke (at most the available stroke) and the energy absorbed over the step (J): limit
    load times the stroke added."""
    if int(sp[SP_KIND]) != STROKING:
        return p, 0.0
    delta = -s
    if sp[SP_K] * (delta - p) > sp[SP_LIMIT]:
        # the absorber cannot stroke past its travel: beyond it the end stop carries the load
        p_new = min(delta - sp[SP_LIMIT] / sp[SP_K], sp[SP_STROKE])
        if p_new > p:
            return p_new, sp[SP_LIMIT] * (p_new - p)
    return p, 0.0


@njit(cache=True, inline="always")
def drift_values(sp: np.ndarray, s: float, v: float, p: float, e: float, a: float, dt: float) -> tuple:
    """``pan_drift`` on the state's values (s, v, p, e): returns them after the half kick, the
    drift and the return mapping, with the half-step velocity last."""
    h = 0.5 * dt
    vh = v + h * a
    s += dt * vh
    p_new, d_e = stroke_update(sp, s, p)
    return s, vh + h * a, p_new, e + d_e, vh


@njit(cache=True, inline="always")
def pan_drift(sp: np.ndarray, st: np.ndarray, a: float, dt: float) -> float:
    """First half of a velocity-Verlet step of the seat state ``st`` under the relative pan
    acceleration ``a`` (m/s^2): half kick, drift, the absorber's return mapping. Leaves ``st[ST_V]``
    at the velocity estimate the dampers see at the new position; returns the half-step velocity."""
    st[ST_S], st[ST_V], st[ST_P], st[ST_E], vh = drift_values(sp, st[ST_S], st[ST_V], st[ST_P], st[ST_E], a, dt)
    return vh


@njit(cache=True, inline="always")
def kick_value(vh: float, a: float, dt: float) -> float:
    """The velocity after the second half of the step, from the half-step one ``vh`` and the new
    relative acceleration ``a``."""
    return vh + 0.5 * dt * a


@njit(cache=True, inline="always")
def pan_kick(st: np.ndarray, vh: float, a: float, dt: float) -> None:
    """Second half of the step (``kick_value``) on the seat state ``st``."""
    st[ST_V] = kick_value(vh, a, dt)


@njit(cache=True, inline="always")
def bottomed(sp: np.ndarray, s: float) -> float:
    """1.0 when the seat is at an end stop or bottomed out, else 0.0."""
    kind = int(sp[SP_KIND])
    if kind == CUSHION:
        return 1.0 if -s >= sp[SP_EPSB] * sp[SP_THICK] else 0.0
    if kind == STROKING:
        return 1.0 if -s > sp[SP_STROKE] else 0.0
    if kind == SUSPENSION:
        return 1.0 if (s < sp[SP_LOWER] or s > sp[SP_UPPER]) else 0.0
    return 0.0


@njit(cache=True)
def static_displacement_of(sp: np.ndarray, load: float) -> float:
    """Pan displacement (m) at which the element carries ``load`` (N, down) at rest, by bisection
    on -1 m .. 0 to below 1e-15 m; NaN when the stroking seat's limit load is below the load (it
    would stroke at rest)."""
    kind = int(sp[SP_KIND])
    if kind == 0 or load == 0.0:
        return 0.0
    if kind == STROKING and load >= sp[SP_LIMIT]:
        return math.nan
    lo, hi = -1.0, 0.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        if element_force(sp, mid, 0.0, 0.0) - load > 0.0:
            lo = mid  # the element pushes more than the load: the pan sits higher
        else:
            hi = mid
    return 0.5 * (lo + hi)


def static_displacement(sp: np.ndarray, load: float) -> float:
    """Pan displacement (m) at which the element carries ``load`` (N, down) at rest."""
    s = static_displacement_of(sp, float(load))
    if math.isnan(s):
        raise ValueError(f"the stroking seat's limit load {sp[SP_LIMIT]:.0f} N is below the static load "
                         f"{load:.0f} N: it would stroke at rest")
    return float(s)


@njit(cache=True)
def stiffest(sp: np.ndarray) -> float:
    """Largest tangent stiffness the element reaches (N/m): bounds the stable internal step."""
    kind = int(sp[SP_KIND])
    if kind == CUSHION:
        h, eb = sp[SP_THICK], sp[SP_EPSB]
        d = 1e-6 * eb
        k_foam = sp[SP_AREA] * (foam_stress(eb, sp[SP_E], sp[SP_EPSD], sp[SP_NEXP])
                                - foam_stress(eb - d, sp[SP_E], sp[SP_EPSD], sp[SP_NEXP])) / (d * h)
        return k_foam + sp[SP_KB]
    if kind == STROKING:
        return sp[SP_K] + sp[SP_STOP_K]
    if kind == SUSPENSION:
        return sp[SP_K] + sp[SP_STOP_K]
    return 0.0


@njit(cache=True)
def most_damped(sp: np.ndarray) -> float:
    """Largest damping the element presents (N s/m): the cushion's foam damping, the stroking seat's
    end-stop damping, the suspension's damper plus its end stop's; with ``stiffest`` it bounds the
    stable internal step (``alone.critical_dt``)."""
    kind = int(sp[SP_KIND])
    if kind == CUSHION:
        return sp[SP_C]
    if kind == STROKING:
        return sp[SP_STOP_C]
    if kind == SUSPENSION:
        return sp[SP_C] + sp[SP_STOP_C]
    return 0.0
