"""The study's potted-spine calibration targets (Cox, chapter 5)."""
import numpy as np
import pytest

from lumbar_fmu.experiments.potted import sacral_displacement
from lumbar_fmu.kernels.layout import J_T12L1, JOINT_NAMES
from lumbar_fmu.parameters import constants as C


@pytest.fixture(scope="module")
def subfailure():
    return sacral_displacement("subfailure")


@pytest.fixture(scope="module")
def failure():
    return sacral_displacement("failure")


def test_calibration_reaches_what_it_reached(subfailure, failure):
    # the calibrated constants (constants.py, calibration.py) give these values: pinned to 0.5 %
    assert subfailure.status == 0 and failure.status == 0
    assert subfailure.peak_displacement == pytest.approx(3e-3)
    assert subfailure.t12l1_peak == pytest.approx(924.0, rel=0.005)
    assert subfailure.t_fz[J_T12L1] == pytest.approx(0.01112, abs=1e-9)  # on the 20 us step grid
    assert failure.peak_displacement == pytest.approx(12.818e-3, rel=1e-9)
    assert failure.t12l1_peak == pytest.approx(4808.9, rel=0.005)
    assert failure.energy_at_peak == pytest.approx(34.50, rel=0.005)
    assert failure.risk == pytest.approx(0.410, rel=0.005)


def test_the_constants_solve_the_calibration():
    # the three calibrated values are the solution of calibration.residuals: their residuals are
    # far below the targets' rounding (924 N, 4809 N, 34.5 J)
    from lumbar_fmu.experiments.calibration import residuals

    r = residuals(np.array([C.K_COMPRESSION_QS_T12L1 / 1e6, C.K_BEND_UPPER_NM_PER_DEG,
                            C.POTTED_FAILURE_D * 1e3]))
    assert np.max(np.abs(r)) < 2e-4, r


def test_validation_against_the_study():
    # the study's bands (validation, not the regression net): every calibration case passes
    from lumbar_fmu.studies.validation import select, validate

    names = ["sub-failure T12/L1 peak (D = 3 mm)", "sub-failure T12/L1 peak time", "failure T12/L1 peak",
             "failure strain energy at the peak", "failure T12/L1 risk"]
    rows = validate(select(names))
    assert [r["name"] for r in rows] == names
    assert [r["name"] for r in rows if not r["pass"]] == []
    assert {r["source"].split(" (")[0] for r in rows} == {"Cox, chapter 5"}


def test_subfailure_every_level_reported_and_loaded(subfailure):
    # every level of the potted spine (T12/L1 ... L5/S1) carries a compressive peak of the same order
    # (a series chain: same transmitted force, axial share set by each joint's tilt)
    peaks = dict(zip(JOINT_NAMES, subfailure.peak_fz))
    for j in ("T12L1", "L1L2", "L2L3", "L3L4", "L4L5", "L5S1"):
        assert 0.8 * C.TARGET_SUBFAILURE_PEAK < peaks[j] < 1.3 * C.TARGET_SUBFAILURE_PEAK, (j, peaks[j])
    js = subfailure.to_json()
    assert set(js["peak"]) == {"T12L1", "L1L2", "L2L3", "L3L4", "L4L5", "L5S1"}


def test_energy_is_work_of_force_over_displacement(failure):
    # E = integral F dz over the sacral displacement, recomputed from the recorded histories
    k = int(np.argmax(failure.fz[:, J_T12L1]))
    e = np.trapezoid(failure.fz[:k + 1, J_T12L1], failure.displacement[:k + 1])
    # the kernel integrates F v dt, this F dd: both trapezoidal, they differ at O(dt^2) ~ 1e-5
    assert e == pytest.approx(failure.energy_at_peak, rel=1e-4)


def test_energy_force_curve_within_band(failure):
    # the study's energy-force curve: about +/-15 % of 34.5 J at 4809 N; the curve must pass through
    # the band as F crosses 4809 N on the loading branch
    f = failure.fz[:, J_T12L1]
    k = int(np.argmax(f))
    i = int(np.searchsorted(f[:k + 1], C.TARGET_FAILURE_PEAK * 0.999))
    assert abs(failure.energy[i] / C.TARGET_FAILURE_ENERGY - 1) < 0.15


def test_peak_displacement_option():
    r = sacral_displacement("subfailure", peak_mm=1.5)
    assert r.peak_displacement == pytest.approx(1.5e-3)
    assert 0 < r.t12l1_peak < C.TARGET_SUBFAILURE_PEAK
    assert np.max(r.displacement) == pytest.approx(1.5e-3, rel=1e-4)


def test_female_subjects_predicted(subfailure):
    # predictions, not calibrations: the softer F50 spine carries less force for the same displacement
    f50 = sacral_displacement("subfailure", subject="F50")
    assert 0.5 * subfailure.t12l1_peak < f50.t12l1_peak < subfailure.t12l1_peak
