"""Many cases side by side: the lane kernels (``kernels.lane_integrator``) on simulations that
share a model structure.

``advance_many`` takes simulations at rest (each with its own model arrays: the same model for a
pulse or seat sweep, per-case parameters for the sensitivity study) and an input table for each,
and returns each case's status and final state, as ``Simulation.advance`` from rest would leave
them (the same arithmetic per case: tested to 1e-12). Cases are grouped by ``structure`` and run
in blocks of LANES; a block's lanes beyond the last case hold no case.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..kernels.lane_integrator import advance_lanes
from ..kernels.lane_layout import (
    FL_BACK, FL_CONTROL, FL_FULL, FL_IAP, FL_POTTED, FL_SEAT, LANES, NCORE, NFLAGS, NK, NOFF, NPFIXED, NX,
    NSLAB, OFF_CPS, OFF_DECAY, OFF_GAIN, OFF_NCPS, OFF_NSTRANDS, OFF_NTIES, OFF_NTISSUE, OFF_ROWS,
    OFF_STRANDS, OFF_TIES, OFF_TISSUE, P_FACTORS, P_IAP, P_IMASS, P_JG, P_JL, P_MASS, P_MUS, P_OPT,
    P_AREA, P_SEAT, S_ACC, S_END, S_FIN, S_OUT, S_STATUS, S_TRACK, S_Y,
)
from ..kernels.layout import (
    IP_ON, ISTEP, JL_AREA, MODE_POTTED, MP_TAU_ACT, MP_TAU_DEACT, NIP, NLAG, NMP, NOPT, NOUT, NPRONY, NQ,
    NJ, NSTATE, NTRACK, OPT_BACK_ON, OPT_CTL_DELAY, OPT_CTL_ON, OPT_MODE, ST_BI, ST_BO, ST_GROUP,
    TI_BODY, TS_BA, TS_BB,
)
from ..kernels.tissue import prony_factors
from ..parameters import constants as C
from .simulation import CoreState, Simulation
from seats.parameters import NSP, SP_KIND

__all__ = ["LANES", "advance_many", "structure"]


@dataclass
class _Case:
    sim: Simulation
    rest: CoreState
    ain: np.ndarray


def structure(sim: Simulation) -> tuple:
    """What the cases of one block must share: the step, the parts the model has and how its
    ties, strands and columns join the bodies (the lane kernels read those from one lane)."""
    m = sim.model
    full = m.full
    opt = m.opt
    return (sim.dt, full, m.seat is None, -1 if m.seat is None else int(m.seat[SP_KIND]),
            int(opt[OPT_MODE]), opt[OPT_BACK_ON] != 0.0, full and opt[OPT_CTL_ON] != 0.0,
            m.iap[IP_ON] != 0.0, m.ties.shape, m.cps.shape, m.strands.shape, m.tissue.shape,
            m.ties[:, TI_BODY].tobytes(), m.strands[:, [ST_BO, ST_BI, ST_GROUP]].tobytes(),
            m.tissue[:, [TS_BA, TS_BB]].tobytes())


def _offsets(sim: Simulation) -> np.ndarray:
    m = sim.model
    off = np.zeros(NOFF, dtype=np.int64)
    row = NPFIXED
    for i, n in ((OFF_TIES, m.ties.size), (OFF_CPS, m.cps.size), (OFF_STRANDS, m.strands.size),
                 (OFF_TISSUE, m.tissue.size), (OFF_DECAY, m.tissue.shape[0] * NPRONY),
                 (OFF_GAIN, m.tissue.shape[0] * NPRONY)):
        off[i] = row
        row += n
    off[OFF_NTIES], off[OFF_NCPS] = m.ties.shape[0], m.cps.shape[0]
    off[OFF_NSTRANDS], off[OFF_NTISSUE] = m.strands.shape[0], m.tissue.shape[0]
    off[OFF_ROWS] = row
    return off


def _flags(sim: Simulation) -> np.ndarray:
    m = sim.model
    f = np.zeros(NFLAGS, dtype=np.int64)
    f[FL_FULL] = m.full
    f[FL_SEAT] = m.seat is not None
    f[FL_POTTED] = int(m.opt[OPT_MODE]) == MODE_POTTED
    f[FL_BACK] = m.opt[OPT_BACK_ON] != 0.0
    f[FL_CONTROL] = m.opt[OPT_CTL_ON] != 0.0
    f[FL_IAP] = m.iap[IP_ON] != 0.0
    return f


def _parameters(sim: Simulation, rows: int) -> np.ndarray:
    """One lane's column of P (``lane_layout``)."""
    m, dt = sim.model, sim.dt
    col = np.zeros(rows)
    col[P_MASS:P_MASS + NQ] = m.mass
    col[P_IMASS:P_IMASS + NQ] = m.imass
    col[P_JG:P_JL] = m.jg.ravel()
    col[P_JL:P_OPT] = m.jl.ravel()
    col[P_OPT:P_OPT + NOPT] = m.opt
    col[P_MUS:P_MUS + NMP] = m.mus
    col[P_IAP:P_IAP + NIP] = m.iap
    if m.full:  # the factors of integrator.advance_with, by the same libm calls
        col[P_FACTORS] = math.exp(-dt / m.mus[MP_TAU_ACT])
        col[P_FACTORS + 1] = math.exp(-dt / m.mus[MP_TAU_DEACT])
        col[P_FACTORS + 2] = math.exp(-dt * NLAG / m.opt[OPT_CTL_DELAY]) if m.opt[OPT_CTL_ON] != 0.0 else 0.0
    if m.seat is not None:
        col[P_SEAT:P_SEAT + NSP] = m.seat
    col[P_AREA:P_AREA + NJ] = m.jl[:, JL_AREA]
    off = _offsets(sim)
    col[off[OFF_TIES]:off[OFF_CPS]] = m.ties.ravel()
    col[off[OFF_CPS]:off[OFF_STRANDS]] = m.cps.ravel()
    col[off[OFF_STRANDS]:off[OFF_TISSUE]] = m.strands.ravel()
    col[off[OFF_TISSUE]:off[OFF_DECAY]] = m.tissue.ravel()
    if m.tissue.shape[0]:
        decay = np.zeros(m.tissue.shape[0] * NPRONY)
        gain = np.zeros_like(decay)
        prony_factors(m.tissue, dt, decay, gain)
        col[off[OFF_DECAY]:off[OFF_GAIN]] = decay
        col[off[OFF_GAIN]:off[OFF_ROWS]] = gain
    return col


def _core(state: CoreState) -> np.ndarray:
    core = np.empty(NCORE)
    core[S_Y:S_Y + NSTATE] = state.y
    core[S_ACC:S_ACC + NQ] = state.acc
    core[S_OUT:S_OUT + NOUT] = state.out
    core[S_TRACK:S_TRACK + NTRACK] = state.track
    return core


def _block(cases: list[_Case]) -> list[tuple[int, CoreState]]:
    lanes = cases + [cases[0]] * (LANES - len(cases))  # the spare lanes: copies, with no steps
    first = cases[0].sim
    off = _offsets(first)
    P = np.stack([_parameters(c.sim, int(off[OFF_ROWS])) for c in lanes], axis=1)
    S = np.zeros((NSLAB, LANES))
    S[:NCORE] = np.stack([_core(c.rest) for c in lanes], axis=1)
    n = max(c.ain.shape[0] - 1 for c in cases)
    S[S_END, :len(cases)] = [c.ain.shape[0] - 1 for c in cases]
    ain = np.zeros((n + 1, 2, LANES))
    for b, c in enumerate(cases):
        ain[:c.ain.shape[0], :, b] = c.ain[:, :2]
    seats = np.stack([c.sim.model.seat if c.sim.model.seat is not None else np.zeros(NSP) for c in lanes])
    S = S.ravel()
    advance_lanes(S, P.ravel(), np.zeros(NK * LANES), np.zeros(NX * LANES), off, _flags(first), seats,
                  ain.ravel(), first.dt, n, C.DRI_OMEGA, C.DRI_ZETA)
    S = S.reshape(NSLAB, LANES)
    results = []
    for b, c in enumerate(cases):
        fin = S[S_FIN:S_FIN + NCORE, b]
        status = int(S[S_STATUS, b])
        steps = status or c.ain.shape[0] - 1
        results.append((status, CoreState(steps * first.dt, fin[S_Y:S_Y + NSTATE].copy(),
                                          fin[S_TRACK:S_TRACK + NTRACK].copy(), fin[S_ACC:S_ACC + NQ].copy(),
                                          fin[S_OUT:S_OUT + NOUT].copy())))
    return results


def advance_many(sims: list[Simulation], ains: list[np.ndarray]) -> list[tuple[int, CoreState]]:
    """Each simulation from its state at rest (t = 0) over its input table ``ains[i]`` (rows
    (az, ax) kinematic, m/s^2, at the step times), side by side: returns (status, final state) per
    case, as ``sim.reset(); sim.advance(ain)`` gives ``status`` and leaves ``sim.state``. The
    simulations are left at rest; one simulation may stand for several cases."""
    if len(sims) != len(ains):
        raise ValueError(f"{len(sims)} simulations for {len(ains)} input tables")
    groups: dict[tuple, list[int]] = {}
    rests: dict[int, CoreState] = {}
    for i, sim in enumerate(sims):
        if id(sim) not in rests:
            sim.reset()
            if sim.state.y[ISTEP] != 0.0:
                raise ValueError("a simulation at rest starts its multirate count at 0")
            rests[id(sim)] = sim.state.copy()
        groups.setdefault(structure(sim), []).append(i)
    results: list = [None] * len(sims)
    for idx in groups.values():
        for start in range(0, len(idx), LANES):
            chunk = idx[start:start + LANES]
            cases = [_Case(sims[i], rests[id(sims[i])], np.ascontiguousarray(ains[i], dtype=float)) for i in chunk]
            for i, r in zip(chunk, _block(cases)):
                results[i] = r
    return results
