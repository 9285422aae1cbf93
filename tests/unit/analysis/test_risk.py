"""Injury risk and criteria (Cox) against their closed forms."""
import math

import numpy as np
import pytest

from lumbar_fmu.analysis.risk import (
    curve_risk, driz, driz_from_peak, faa_lumbar, named_curves, t12l1_risk, weibull,
    weibull_inverse,
)
from lumbar_fmu.experiments.seated import run
from lumbar_fmu.model.assembly import build_model
from lumbar_fmu.parameters import constants as C
from lumbar_fmu.solve.simulation import Simulation


def test_m50_fifty_percent_at_5237():
    assert t12l1_risk(5237.0, "M50") == pytest.approx(0.5, abs=5e-4)
    assert weibull_inverse(0.5, C.RISK_SHAPE_M50, C.RISK_SCALE_M50) == pytest.approx(5237.0, rel=1e-3)


def test_failure_target_risk_closed_form():
    # 4809 N: P = 1 - exp(-(4809/5873)^3.199) = 0.410
    p = 1 - math.exp(-((4809 / 5873) ** 3.199))
    assert t12l1_risk(4809.0) == pytest.approx(p)
    assert p == pytest.approx(0.41, abs=0.005)


@pytest.mark.parametrize("subject,ratio", [("F50", 0.871), ("F85", 1.027)])
def test_female_force_scaling(subject, ratio):
    # the female curve at F equals the M50 curve at F / ratio (T12/L1 endplate-area ratio)
    for f in (2000.0, 5237.0 * ratio, 8000.0):
        assert t12l1_risk(f, subject) == pytest.approx(t12l1_risk(f / ratio, "M50"), rel=1e-12)
    assert t12l1_risk(5237.0 * ratio, subject) == pytest.approx(0.5, abs=5e-4)


def test_named_curves():
    curves = named_curves()
    assert set(curves) == {"male_1945", "male_2010", "female_1945", "female_2010"}
    _k, s = curves["male_2010"]
    assert curve_risk(s, "male_2010") == pytest.approx(1 - math.exp(-1))
    assert curve_risk(3000.0, "male_2010") == pytest.approx(t12l1_risk(3000.0, "M50"))
    with pytest.raises(ValueError, match="unknown risk curve"):
        curve_risk(1000.0, "nope")


def test_weibull_zero_below_zero_force():
    assert weibull(-100.0, 3.2, 5873.0) == 0.0
    assert np.all(np.diff(weibull(np.linspace(0, 1e4, 50), 3.2, 5873.0)) >= 0)


@pytest.mark.parametrize("a_g", [5.0, 10.0, 15.0])
def test_driz_long_step_closed_form(a_g):
    # step of A g, long enough to ring out: DRI = wn^2 x_max / g = (1 + exp(-zeta pi / sqrt(1-zeta^2))) A
    z = C.DRI_ZETA
    overshoot = 1 + math.exp(-z * math.pi / math.sqrt(1 - z * z))
    assert overshoot == pytest.approx(1.486, abs=5e-4)
    t = np.linspace(0, 0.5, 50001)
    assert driz(t, np.full_like(t, a_g * C.GRAVITY)) == pytest.approx(overshoot * a_g, rel=1e-4)
    # and the integrator's own DRI oscillator, driven by a long step through the seat input
    sim = Simulation(build_model("M50", "seated"))
    n = int(0.5 / sim.dt)
    ain = np.zeros((n + 1, 2))
    ain[1:, 0] = a_g * C.GRAVITY
    ain[0, 0] = 0.5 * a_g * C.GRAVITY  # the jump at t = 0 sits at the mid-value (trapezoid)
    sim.advance(ain)
    from lumbar_fmu.kernels.layout import TR_DRI_XMAX

    assert driz_from_peak(sim.track[TR_DRI_XMAX]) == pytest.approx(overshoot * a_g, rel=2e-3)


def test_run_driz_matches_independent_lsim():
    r = run("faa-25.562-b1")
    t = np.linspace(0, r.pulse.duration + 0.15, 30001)
    assert r.driz == pytest.approx(driz(t, r.pulse.az(t)), rel=1e-3)


def test_faa_lumbar_check():
    assert faa_lumbar(6000.0)["pass"] is True
    assert faa_lumbar(7000.0)["pass"] is False
    assert faa_lumbar(6672.0)["margin_N"] == 0.0
