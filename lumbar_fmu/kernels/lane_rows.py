"""Row helpers of the lane kernels (``lane_layout``): bounded run-time rows, copies and sums of
rows, a two-point element's contributions, and ``planar.cos_sin`` for every lane."""
from __future__ import annotations


import numpy as np
from numba import njit


from .lane_layout import LANES, X_A, X_B
from .planar import FAST, POLY_ANGLE, cos_sin, cos_sin_poly

L = LANES


#: the largest row a lane kernel indexes (``row``)
MAX_ROW = 1 << 16


@njit(cache=True, inline="always", error_model="numpy")
def row(x: int) -> int:
    """A row chosen at run time (a table's offset, a body of a strand), bounded to 0 ... MAX_ROW:
    LLVM then knows that ``row * LANES + b`` neither wraps nor goes negative, so the index needs
    no wrap-around select and the loop over the lanes stays affine (else it is not vectorised)."""
    return min(max(x, 0), MAX_ROW)


@njit(cache=True, inline="always", fastmath=FAST, error_model="numpy")
def lane_cos_sin(S: np.ndarray, src: int, dst_c: int, dst_s: int) -> None:
    """Rows ``dst_c``, ``dst_s`` = ``planar.cos_sin`` of row ``src``, every lane."""
    src, dst_c, dst_s = row(src), row(dst_c), row(dst_s)
    far = 0
    for b in range(L):
        x = S[src * L + b]
        c, s = cos_sin_poly(x)
        S[dst_c * L + b] = c
        S[dst_s * L + b] = s
        far += 1 if abs(x) >= POLY_ANGLE else 0
    if far:
        for b in range(L):
            x = S[src * L + b]
            if abs(x) >= POLY_ANGLE:
                c, s = cos_sin(x)
                S[dst_c * L + b] = c
                S[dst_s * L + b] = s


@njit(cache=True, inline="always", error_model="numpy")
def add_rows(S: np.ndarray, dst: int, X: np.ndarray, src: int, n: int) -> None:
    """Rows ``dst`` ... ``dst + n`` of ``S`` += rows ``src`` ... of ``X``, every lane."""
    for i in range(n):
        d, s = row(dst + i), row(src + i)
        for b in range(L):
            S[d * L + b] += X[s * L + b]


@njit(cache=True, inline="always", error_model="numpy")
def sub_rows(S: np.ndarray, dst: int, X: np.ndarray, src: int, n: int) -> None:
    """Rows ``dst`` ... ``dst + n`` of ``S`` -= rows ``src`` ... of ``X``, every lane."""
    for i in range(n):
        d, s = row(dst + i), row(src + i)
        for b in range(L):
            S[d * L + b] -= X[s * L + b]


@njit(cache=True, inline="always", error_model="numpy")
def copy_rows(D: np.ndarray, dst: int, S: np.ndarray, src: int, n: int) -> None:
    """Rows ``dst`` ... ``dst + n`` of ``D`` = rows ``src`` ... of ``S``, every lane."""
    for i in range(n):
        d, s = row(dst + i), row(src + i)
        for b in range(L):
            D[d * L + b] = S[s * L + b]


@njit(cache=True, inline="always", error_model="numpy")
def pair_contribution(X: np.ndarray, b: int, rax: float, raz: float, rbx: float, rbz: float, fx: float,
                      fz: float) -> None:
    """``planar.apply_pair``'s terms for lane ``b`` into X_A (added to body a) and X_B (taken from
    body b): ``apply_pair_rows`` sums them."""
    X[X_A * L + b] = fx
    X[(X_A + 1) * L + b] = fz
    X[(X_A + 2) * L + b] = raz * fx - rax * fz
    X[X_B * L + b] = fx
    X[(X_B + 1) * L + b] = fz
    X[(X_B + 2) * L + b] = rbz * fx - rbx * fz


@njit(cache=True, inline="always", error_model="numpy")
def apply_pair_rows(S: np.ndarray, base: int, ba: int, bb: int, X: np.ndarray) -> None:
    """``planar.apply_pair`` of the contributions in X into the generalized forces from row ``base``."""
    add_rows(S, base + 3 * ba, X, X_A, 3)
    sub_rows(S, base + 3 * bb, X, X_B, 3)
