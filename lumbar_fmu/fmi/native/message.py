"""The engines' message slot (``memory``): a code, a level and up to eight numbers, which the C
layer formats with the FMU's message table and logs."""
from __future__ import annotations

import numpy as np
from numba import njit

from .memory import MSG_ARG, MSG_CODE, MSG_LEVEL


@njit(cache=True)
def message(msg: np.ndarray, code: int, level: int, a0: float = 0.0, a1: float = 0.0, a2: float = 0.0,
            a3: float = 0.0, a4: float = 0.0, a5: float = 0.0, a6: float = 0.0, a7: float = 0.0) -> None:
    """Put a message (code, level, arguments) in the message slot for the C layer to log."""
    msg[MSG_CODE] = code
    msg[MSG_LEVEL] = level
    msg[MSG_ARG] = a0
    msg[MSG_ARG + 1] = a1
    msg[MSG_ARG + 2] = a2
    msg[MSG_ARG + 3] = a3
    msg[MSG_ARG + 4] = a4
    msg[MSG_ARG + 5] = a5
    msg[MSG_ARG + 6] = a6
    msg[MSG_ARG + 7] = a7
