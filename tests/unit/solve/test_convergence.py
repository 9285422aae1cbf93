"""Convergence as the step shrinks, and the default step against the integrator's stability limit."""
import pytest

from lumbar_fmu.experiments.potted import sacral_displacement
from lumbar_fmu.experiments.seated import run
from lumbar_fmu.model.assembly import build_model
from lumbar_fmu.parameters import constants as C
from lumbar_fmu.parameters.constants import STEP_SAFETY as SAFETY
from lumbar_fmu.solve.timestep import critical_step


def _rel(a, b):
    return abs(a - b) / abs(b)


@pytest.mark.parametrize("case", ["subfailure", "failure"])
def test_potted_halving_step(case):
    dt = C.DEFAULT_DT["potted"]
    a = sacral_displacement(case, dt=dt)
    b = sacral_displacement(case, dt=dt / 2)
    for j in range(6):
        assert _rel(a.peak_fz[j], b.peak_fz[j]) < 0.01


@pytest.mark.parametrize("pulse", ["faa-25.562-b1", "ubb-halfsine-15g-10ms", "faa-27.562-b1"])
@pytest.mark.parametrize("activation", ["none", "relaxed", "tensed"])
def test_seated_halving_step(pulse, activation):
    dt = C.DEFAULT_DT["seated"]
    kw = dict(activation="none", muscles=False, iap=False) if activation == "none" else dict(
        activation=activation)
    a = run(pulse, dt=dt, **kw)
    b = run(pulse, dt=dt / 2, **kw)
    for j, v in a.peak.items():
        assert _rel(v["Fz"], b.peak[j]["Fz"]) < 0.01, j
    assert _rel(a.driz, b.driz) < 0.01


@pytest.mark.parametrize("subject", ["M50", "F50", "F85"])
@pytest.mark.parametrize("boundary", ["seated", "potted", "standing"])
@pytest.mark.parametrize("muscles", [False, True])
def test_default_step_within_stability_limit(subject, boundary, muscles):
    kw = dict(muscles=True, iap=True, activation=[0.5] * 11) if muscles else {}
    crit = critical_step(build_model(subject, boundary, **kw))
    assert C.DEFAULT_DT[boundary] <= SAFETY * crit * 1.0001
