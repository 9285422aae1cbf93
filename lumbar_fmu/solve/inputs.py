"""The one input table of a run: the driver's acceleration (az, ax) at every internal step.

Every run (the API's seated and potted experiments, each study case) samples its input here, with
one rule for the number of steps: the fewest whole steps that cover the duration.
"""
from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np


def step_count(duration: float, dt: float) -> int:
    """Internal steps of ``dt`` (s) covering ``duration`` (s): at least one."""
    return max(1, math.ceil(duration / dt - 1e-9))


def input_table(az: Callable[[np.ndarray], np.ndarray], ax: Callable[[np.ndarray], np.ndarray] | None,
                duration: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Step times ``t`` (n + 1,) and the table ``ain`` (n + 1, 2) of ``az(t)``, ``ax(t)`` (m/s^2;
    ``ax`` None: zero) for a run of ``duration`` s at the step ``dt``."""
    n = step_count(duration, dt)
    t = np.arange(n + 1) * dt
    ain = np.zeros((n + 1, 2))
    ain[:, 0] = az(t)
    if ax is not None:
        ain[:, 1] = ax(t)
    return t, ain
