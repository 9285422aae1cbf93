"""The numbers Cox's dissertation gives are the ones the model carries.

Model constants are checked by their effect (the golden results); these are the references and
protocol values that no output depends on: the calibration targets the validation compares with,
the DRIz reference levels, the activation optimisation's constraints, starts and bounds."""
import pytest

from lumbar_fmu.parameters import constants as C

STUDY = {
    # Cox, chapter 5: the study's potted-spine results
    "TARGET_SUBFAILURE_PEAK": 924.0, "TARGET_FAILURE_PEAK": 4809.0, "TARGET_FAILURE_ENERGY": 34.5,
    "TARGET_FAILURE_RISK": 0.41, "POTTED_SUBFAILURE_D": 3.0e-3, "POTTED_PULSE_DURATION": 0.024,
    # Cox: risk and criteria
    "DRI_5PCT": 18.0, "DRI_AEP55_LIMIT": 17.7, "FAA_LUMBAR_LIMIT": 6672.0, "RISK_SHAPE_M50": 3.199,
    "RISK_SCALE_M50": 5873.0, "DRI_OMEGA": 52.9, "DRI_ZETA": 0.224,
    # Cox, chapter 3: the activation optimisation
    "T12L1_COMPRESSION_LIMIT": 5237.0, "TORSO_AP_LIMIT": 3.0e-3, "RELAXED_START": 0.15,
    "RELAXED_BOUNDS": (0.001, 0.25), "TENSED_START": 0.01, "TENSED_BOUNDS": (0.001, 1.0),
    # Cox: bodies, muscles, IAP
    "TORSO_MASS": 18.94, "TORSO_X": 0.027, "TORSO_Z": 0.45, "SIGMA_MAX": 0.5e6,
    "TAU_ACTIVATION": 0.015, "TAU_DEACTIVATION": 0.040, "IAP_VOLUME": 8.67e-3, "IAP_DENSITY": 993.36,
    "IAP_E": 78.96e3, "IAP_NU": 0.33, "COM_SF": 2.0, "K_BEND_NM_PER_DEG": 6.77,
    # Cox: frames and gravity
    "GRAVITY": 9.80665,
}


@pytest.mark.parametrize("name", sorted(STUDY))
def test_the_study_number(name):
    assert getattr(C, name) == STUDY[name]


def test_the_50_percent_force_is_the_studys():
    # 50 % T12/L1 risk at 5237 N (Cox): the Weibull scale and shape give it
    assert C.RISK_SCALE_M50 * 0.6931471805599453 ** (1 / C.RISK_SHAPE_M50) == pytest.approx(
        C.T12L1_COMPRESSION_LIMIT, rel=2e-4)
