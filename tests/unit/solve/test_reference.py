"""The Numba fixed-step integrator against the SciPy solve_ivp reference (same equations)."""
import numpy as np
import pytest

from lumbar_fmu.analysis.risk import driz_from_peak
from lumbar_fmu.experiments.potted import sacral_acceleration, sacral_displacement
from lumbar_fmu.experiments.pulses import parse_pulse
from lumbar_fmu.experiments.seated import run
from lumbar_fmu.kernels.layout import J_T12L1
from lumbar_fmu.model.assembly import build_model
from lumbar_fmu.model.occupant import Occupant
from lumbar_fmu.parameters.anatomy import CONTRACT_JOINTS, JOINT_NAMES
from lumbar_fmu.solve.reference import integrate


def test_potted_subfailure_matches_reference():
    d = 3e-3
    ref = integrate(build_model("M50", "potted"), lambda t: sacral_acceleration(np.asarray(t), d),
                    lambda t: 0.0, 0.040)
    nb = sacral_displacement("subfailure")
    for j in range(6):  # the six joints of the potted spine (T11/T12 sits in the fixture)
        assert nb.peak_fz[j] == pytest.approx(ref.peak_fz[j], rel=0.005), JOINT_NAMES[j]
    assert nb.energy_at_peak == pytest.approx(ref.energy_at_peak, rel=0.005)


CONFIGS = {
    "bare": dict(activation="none", muscles=False, iap=False),
    "relaxed": dict(activation="relaxed"),
    "tensed": dict(activation="tensed"),
}


@pytest.mark.parametrize("config", list(CONFIGS))
@pytest.mark.parametrize("pulse", ["halfsine:10g:100ms", "faa-25.562-b1-spine"])
def test_seated_pulse_matches_reference(pulse, config):
    # the full model's strands are evaluated every second step (multirate): the reference evaluates
    # them continuously
    p = parse_pulse(pulse)
    dur = p.duration + 0.05
    kw = CONFIGS[config]
    model = Occupant("M50", kw["activation"], kw.get("muscles", True), kw.get("iap", True)).model("seated")
    ref = integrate(model, lambda t: float(p.az(t)), lambda t: float(p.ax(t)), dur, rtol=1e-9, atol=1e-11)
    nb = run(p, duration=dur, **kw)
    for name in CONTRACT_JOINTS:
        j = JOINT_NAMES.index(name)
        assert nb.peak[name]["Fz"] == pytest.approx(ref.peak_fz[j], rel=0.005), name
        assert nb.peak[name]["Fx"] == pytest.approx(ref.peak_fx[j], rel=0.005), name
        assert nb.peak[name]["My"] == pytest.approx(ref.peak_my[j], rel=0.005), name
    assert nb.driz == pytest.approx(driz_from_peak(ref.dri_xmax), rel=0.005)
    assert nb.t12l1_peak == pytest.approx(ref.peak_fz[J_T12L1], rel=0.005)
    from lumbar_fmu.kernels.layout import OUT_IAP

    if kw.get("iap", True):
        assert nb.iap.max() == pytest.approx(ref.out[:, OUT_IAP].max(), rel=0.005)
