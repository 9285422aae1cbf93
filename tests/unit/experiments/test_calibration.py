"""The seed study's potted-spine calibration targets (brief section 9)."""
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


def test_subfailure_peak_and_timing(subfailure):
    # 924 N within 10 %, at 10-14 ms (seed chapter 5)
    assert subfailure.status == 0
    assert subfailure.peak_displacement == pytest.approx(3e-3)
    assert subfailure.t12l1_peak == pytest.approx(C.TARGET_SUBFAILURE_PEAK, rel=0.10)
    assert 0.010 <= subfailure.t_fz[J_T12L1] <= 0.014


def test_subfailure_every_level_reported_and_loaded(subfailure):
    # every level of the potted spine (T12/L1 ... L5/S1) carries a compressive peak of the same order
    # (a series chain: same transmitted force, axial share set by each joint's tilt)
    peaks = dict(zip(JOINT_NAMES, subfailure.peak_fz))
    for j in ("T12L1", "L1L2", "L2L3", "L3L4", "L4L5", "L5S1"):
        assert 0.8 * C.TARGET_SUBFAILURE_PEAK < peaks[j] < 1.3 * C.TARGET_SUBFAILURE_PEAK, (j, peaks[j])
    js = subfailure.to_json()
    assert set(js["peak"]) == {"T12L1", "L1L2", "L2L3", "L3L4", "L4L5", "L5S1"}


def test_failure_targets(failure):
    # 4809 N within 10 %, strain energy 34.5 J within 15 %, risk 0.41 within 0.05
    assert failure.status == 0
    assert failure.t12l1_peak == pytest.approx(C.TARGET_FAILURE_PEAK, rel=0.10)
    assert failure.energy_at_peak == pytest.approx(C.TARGET_FAILURE_ENERGY, rel=0.15)
    assert failure.risk == pytest.approx(C.TARGET_FAILURE_RISK, abs=0.05)


def test_energy_is_work_of_force_over_displacement(failure):
    # E = integral F dz over the sacral displacement, recomputed from the recorded histories
    k = int(np.argmax(failure.fz[:, J_T12L1]))
    e = np.trapezoid(failure.fz[:k + 1, J_T12L1], failure.displacement[:k + 1])
    # the kernel integrates F v dt, this F dd: both trapezoidal, they differ at O(dt^2) ~ 1e-5
    assert e == pytest.approx(failure.energy_at_peak, rel=1e-4)


def test_energy_force_curve_within_band(failure):
    # the seed's energy-force curve: about +/-15 % of 34.5 J at 4809 N; the curve must pass through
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
