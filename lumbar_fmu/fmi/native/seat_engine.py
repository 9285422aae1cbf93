"""What the native seat FMUs compute: ``seats.alone``'s kernels on flat arrays, for the C layer.

- ``seat_init``: the seat's parameter array from the parameter values (``seats.parameters.
  seat_array``), its internal step (``critical_dt``) and its static displacement under the occupant
  load and the payload (``static_displacement_of``), the state at rest as ``SeatAlone.reset``;
- ``seat_step``: one communication step as ``fmi.seat.SeatFmuCore._step``: the floor acceleration
  held, the occupant force held or ramped at the rate of its last two values (``advance_ramp``).

The C layer has checked every input (finite, within its declared range) before a step.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from seats.alone import NO, NY, O_BOTTOM, Y_S, _start, advance_ramp, critical_dt
from seats.elements import static_displacement_of
from seats.parameters import SP_LIMIT, SP_MASS, seat_array

from .memory import LEVEL_ERROR, LEVEL_INFO, LEVEL_WARNING
from .message import message

SS_T, SS_DT, SS_LAST_T, SS_LAST_FZ, SS_HAVE_LAST, SS_S0 = range(6)
SS_Y = 8
SS_OUT = SS_Y + NY
NSTATE_SEAT = SS_OUT + NO

#: the value references the engine reads, in this order (``seat_entries``)
(K_FLOOR_AZ, K_OCC_FZ, K_PARAM0, K_NPARAM, K_PRELOAD, K_PAYLOAD, K_GRAVITY, K_EXTRAPOLATE) = range(8)

M_STROKES_AT_REST, M_PRELOAD_MISMATCH, M_NOT_FINITE, M_SEAT_READY = range(30, 34)


def seat_messages(model_identifier: str) -> dict[int, str]:
    """The seat engine's messages (printf formats of its arguments), as ``fmi.seat`` words them."""
    return {
        M_STROKES_AT_REST: "the stroking seat's limit load %.0f N is below the static load %.0f N: it "
                           "would stroke at rest",
        M_PRELOAD_MISMATCH: "the occupant pushes %.1f N on the pan at the first step but the seat was "
                            "settled under occupant_static_load = %.1f N: set it to the occupant's static "
                            "seat.Fz to start without a transient",
        M_NOT_FINITE: "the seat state stopped being finite %d internal steps into the step",
        M_SEAT_READY: f"{model_identifier} ready (native): static pan displacement %.2f mm under %.1f N "
                      "occupant load and %g kg payload, internal step %.0f us",
    }


@njit(cache=True)
def seat_init(values: np.ndarray, msg: np.ndarray, state: np.ndarray, sp: np.ndarray, kind: int,
              vr: np.ndarray) -> int:
    """The seat at rest for the parameters in ``values``; 0, or 1 with the reason in ``msg``."""
    p0 = vr[K_PARAM0]
    seat_array(kind, values[p0:p0 + vr[K_NPARAM]], sp)
    preload, payload, g = values[vr[K_PRELOAD]], values[vr[K_PAYLOAD]], values[vr[K_GRAVITY]]
    load = preload + (sp[SP_MASS] + payload) * g
    s0 = static_displacement_of(sp, load)
    if math.isnan(s0):
        message(msg, M_STROKES_AT_REST, LEVEL_ERROR, sp[SP_LIMIT], load)
        return 1
    state[:] = 0.0
    state[SS_DT] = critical_dt(sp, payload)
    state[SS_S0] = s0
    y = state[SS_Y:SS_Y + NY]
    y[Y_S] = s0
    _start(y, state[SS_OUT:SS_OUT + NO], sp, 0.0, preload, payload, g)
    message(msg, M_SEAT_READY, LEVEL_INFO, s0 * 1e3, preload, payload, state[SS_DT] * 1e6)
    return 0


@njit(cache=True)
def seat_step(values: np.ndarray, msg: np.ndarray, state: np.ndarray, sp: np.ndarray, h: float,
              vr: np.ndarray) -> int:
    """One communication step of ``h`` s; 0, or 2 when the state stopped being finite."""
    az, fz = values[vr[K_FLOOR_AZ]], values[vr[K_OCC_FZ]]
    preload, payload, g = values[vr[K_PRELOAD]], values[vr[K_PAYLOAD]], values[vr[K_GRAVITY]]
    t = state[SS_T]
    rate = 0.0
    if state[SS_HAVE_LAST] == 0.0:
        if abs(fz - preload) > max(0.05 * preload, 10.0):
            message(msg, M_PRELOAD_MISMATCH, LEVEL_WARNING, fz, preload)
    elif values[vr[K_EXTRAPOLATE]] != 0.0:
        rate = (fz - state[SS_LAST_FZ]) / max(t - state[SS_LAST_T], 1e-12)
    state[SS_HAVE_LAST] = 1.0
    state[SS_LAST_T] = t
    state[SS_LAST_FZ] = fz
    dt = state[SS_DT]
    n = max(1, math.ceil(h / dt - 1e-9))
    status = advance_ramp(state[SS_Y:SS_Y + NY], state[SS_OUT:SS_OUT + NO], sp, h / n, n, az, fz, rate,
                          payload, g)
    state[SS_T] = t + h
    if status:
        message(msg, M_NOT_FINITE, LEVEL_ERROR, status)
        return 2
    return 0


@njit(cache=True)
def seat_outputs(values: np.ndarray, state: np.ndarray, out_vr: np.ndarray, out_index: np.ndarray) -> None:
    """Every output from the state (``bottomed`` as 0/1)."""
    out = state[SS_OUT:SS_OUT + NO]
    for k in range(out_vr.size):
        i = out_index[k]
        values[out_vr[k]] = (1.0 if out[i] > 0.5 else 0.0) if i == O_BOTTOM else out[i]
