"""The C entry points of the native seat FMUs (``engine_init``, ``engine_step``, as for LumbarSpine:
see ``occupant_entries``), one pair per seat kind; the model section holds the seat's parameter
array (NSP floats), filled at initialisation."""
from __future__ import annotations

import numpy as np
from numba import cfunc, njit, types

from seats.alone import O_BOTTOM, O_EABS, O_FEL, O_PAN_AZ, O_S, O_STROKE, O_V
from seats.parameters import KINDS, NSP, PARAMETERS

from ..variables import SEAT_LOADING, seat_variables
from .carve import head_of, message_of, model_of, state_of, values_of
from .seat_engine import NSTATE_SEAT, seat_init, seat_outputs, seat_step

#: every seat output and where it comes from in ``seats.alone``'s outputs
SOURCES = {"seat.az": O_PAN_AZ, "seat.vz": O_V, "seat.z": O_S, "seat.force": O_FEL, "stroke_used": O_STROKE,
           "energy_absorbed": O_EABS, "bottomed": O_BOTTOM}
NSTATE_FMU = NSTATE_SEAT
NWORK_FMU = 0


def value_references(kind: str) -> np.ndarray:
    """The value references the seat engine reads (K_* of ``seat_engine``)."""
    names = [v.name for v in seat_variables(kind)]
    params = [p.name for p in PARAMETERS[kind]]
    p0 = names.index(params[0])
    assert names[p0:p0 + len(params)] == params
    preload, payload, gravity = (names.index(n) for n in SEAT_LOADING)
    return np.array([names.index("floor.az"), names.index("occupant.Fz"), p0, len(params), preload, payload,
                     gravity, names.index("extrapolate_occupant_force")], dtype=np.int64)


def output_table(kind: str) -> tuple[np.ndarray, np.ndarray]:
    names = [v.name for v in seat_variables(kind)]
    rows = [(names.index(n), i) for n, i in SOURCES.items() if n in names]
    a = np.array(rows, dtype=np.int64)
    return a[:, 0].copy(), a[:, 1].copy()


def model_data(kind: str) -> np.ndarray:
    """The model section's initial content: room for the parameter array."""
    return np.zeros(NSP)


_MEM = types.CPointer(types.float64)


def entry_points(kind: str) -> dict[str, object]:
    """The compiled ``cfunc``s of the seat of ``kind`` by C name."""
    code = KINDS.index(kind)
    vr = value_references(kind)
    out_vr, out_index = output_table(kind)

    @njit
    def _init(p):
        values = values_of(p)
        state = state_of(p, NSTATE_SEAT)
        sp = _sp(p)
        status = seat_init(values, message_of(p), state, sp, code, vr)
        if status == 0:
            seat_outputs(values, state, out_vr, out_index)
        return status

    @njit
    def _step(p, h):
        values = values_of(p)
        state = state_of(p, NSTATE_SEAT)
        status = seat_step(values, message_of(p), state, _sp(p), h, vr)
        seat_outputs(values, state, out_vr, out_index)
        return status

    init = cfunc(types.int32(_MEM), error_model="numpy")(_init.py_func)
    step = cfunc(types.int32(_MEM, types.float64), error_model="numpy")(_step.py_func)
    return {"engine_init": init, "engine_step": step}


@njit(inline="always")
def _sp(p):
    return head_of(model_of(p), NSP)
