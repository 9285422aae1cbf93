"""Calibration of the axial joint law to the study's potted-spine targets (Cox, chapter 5).

Three targets fix three unknowns: the quasi-static linear-region compressive stiffness of T12/L1
(``K_COMPRESSION_QS_T12L1``; the other levels follow E*A/L), the flexion/extension stiffness of the
levels above L5/S1 (``K_BEND_UPPER_NM_PER_DEG``, which the study does not give), and the failure-case
sacral displacement (``POTTED_FAILURE_D``):

1. sub-failure, D = 3 mm: T12/L1 peak compression 924 N;
2. failure: T12/L1 peak 4809 N;
3. failure: strain energy at that peak 34.5 J.

Everything else (geometry, masses, dampers, tension, shear and bending laws, COM_SF = 2) stays at
its published value. The solve runs the same experiment code as ``lumbar-fmu experiment`` and uses
``scipy.optimize.least_squares`` on the relative errors.

Calibrated values (M50, at its default 20 us step), recorded in ``parameters/constants.py``:
K_COMPRESSION_QS_T12L1 = 3.420e6 N/m, K_BEND_UPPER_NM_PER_DEG = 32.30 N m/deg and
POTTED_FAILURE_D = 12.818 mm, which reach 924.0 N, 4808.9 N and 34.50 J (the tests pin them).
Run ``python -m lumbar_fmu.experiments.calibration`` to repeat it.
"""
from __future__ import annotations

import numpy as np

from ..model.parameter_sets import JointParameters
from ..parameters import constants as C
from .potted import sacral_displacement


def residuals(x: np.ndarray) -> np.ndarray:
    """Relative errors of the three targets at x = (k_qs [MN/m], k_bend_upper [N m/deg], D_f [mm])."""
    jp = JointParameters(k_compression_qs=x[0] * 1e6, k_bend_upper=x[1] / C.DEG)
    sub = sacral_displacement("subfailure", joints=jp)
    fail = sacral_displacement("failure", peak_mm=x[2], joints=jp)
    return np.array([
        sub.t12l1_peak / C.TARGET_SUBFAILURE_PEAK - 1.0,
        fail.t12l1_peak / C.TARGET_FAILURE_PEAK - 1.0,
        fail.energy_at_peak / C.TARGET_FAILURE_ENERGY - 1.0,
    ])


def calibrate(x0: tuple = (3.0, 20.0, 13.0)) -> dict:
    """Solve for the three calibrated values; returns them with the residuals reached."""
    from scipy.optimize import least_squares

    sol = least_squares(residuals, np.asarray(x0, float), bounds=([0.1, 1.0, 5.0], [50.0, 200.0, 20.0]),
                        x_scale=[1.0, 10.0, 1.0], xtol=1e-12, ftol=1e-12, gtol=1e-12)
    k, kb, d = sol.x
    return {"K_COMPRESSION_QS_T12L1": k * 1e6, "K_BEND_UPPER_NM_PER_DEG": kb,
            "POTTED_FAILURE_D": d * 1e-3, "relative_errors": residuals(sol.x).tolist()}


if __name__ == "__main__":
    import json

    print(json.dumps(calibrate(), indent=2))
