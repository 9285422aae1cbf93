"""Arrays carved out of an instance's memory block (``memory``): no allocation, for the C entry points.

Every function takes the block's base pointer (float64*) and gives views of its sections: the
values, the message slot, the engine's state, the model data and the work area.
"""
from __future__ import annotations

from numba import carray, njit

from .memory import H_MODEL, H_MSG, H_NV, H_STATE, H_VALUES, H_WORK, NHEADER, NMSG
from .pointer import as_int64, offset


@njit(inline="always")
def section(p, slot):
    """The pointer to the section whose offset is in header slot ``slot``."""
    hdr = carray(p, (NHEADER,))
    return offset(p, int(hdr[slot]))


@njit(inline="always")
def values_of(p):
    hdr = carray(p, (NHEADER,))
    return carray(offset(p, int(hdr[H_VALUES])), (int(hdr[H_NV]),))


@njit(inline="always")
def message_of(p):
    return carray(section(p, H_MSG), (NMSG,))


@njit(inline="always")
def state_of(p, n):
    return carray(section(p, H_STATE), (n,))


@njit(inline="always")
def model_of(p):
    return section(p, H_MODEL)


@njit(inline="always")
def work_of(p):
    return section(p, H_WORK)


@njit(inline="always")
def vector(base, head, slot, n):
    """The float64 vector of ``n`` at offset ``head[slot]`` of ``base``."""
    return carray(offset(base, int(head[slot])), (n,))


@njit(inline="always")
def matrix(base, head, slot, rows, cols):
    """The (rows, cols) float64 matrix at offset ``head[slot]`` of ``base``."""
    return carray(offset(base, int(head[slot])), (rows, cols))


@njit(inline="always")
def indices(base, head, slot, n):
    """The int64 vector of ``n`` stored (as its bits) at offset ``head[slot]`` of ``base``."""
    return carray(as_int64(offset(base, int(head[slot]))), (n,))


@njit(inline="always")
def take(base, pos, n):
    """``n`` floats of work at ``pos``, and the position after them."""
    return carray(offset(base, pos), (n,)), pos + n


@njit(inline="always")
def take2(base, pos, rows, cols):
    """A (rows, cols) matrix of work at ``pos``, and the position after it."""
    return carray(offset(base, pos), (rows, cols)), pos + rows * cols


@njit(inline="always")
def head_of(base, n):
    """The first ``n`` floats at ``base`` (a data block's header)."""
    return carray(base, (n,))
