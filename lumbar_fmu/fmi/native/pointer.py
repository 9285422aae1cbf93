"""Pointer arithmetic for the C entry points: a ``CPointer`` moved by a number of elements."""
from __future__ import annotations

from numba import types
from numba.extending import intrinsic


@intrinsic
def offset(typingctx, ptr, k):
    """``ptr + k`` (elements), as C would: a view into caller-owned memory, no allocation."""
    if not isinstance(ptr, types.CPointer) or not isinstance(k, types.Integer):
        return None

    def codegen(context, builder, sig, args):
        return builder.gep(args[0], [args[1]])

    return ptr(ptr, k), codegen


@intrinsic
def as_int64(typingctx, ptr):
    """The memory at ``ptr`` (float64) seen as int64: index arrays kept in the float blocks."""
    if not isinstance(ptr, types.CPointer):
        return None

    def codegen(context, builder, sig, args):
        return builder.bitcast(args[0], context.get_value_type(types.CPointer(types.int64)))

    return types.CPointer(types.int64)(ptr), codegen
