"""The model's valid range: the kernel's check (every bound, NaN) and the error that names it."""
import math

import numpy as np
import pytest

from lumbar_fmu.kernels.integrator import out_of_range
from lumbar_fmu.kernels.layout import (
    NOUT, OPT_MAX_ACCELERATION, OPT_MAX_DEFORMATION, OPT_MIN_IAP, OUT_COMPRESSION, OUT_FZ, OUT_IAP,
    OUT_PELVIS_AZ, OUT_TORSO_AZ,
)
from lumbar_fmu.model.occupant import Occupant
from lumbar_fmu.parameters import constants as C
from lumbar_fmu.solve.simulation import Simulation


@pytest.fixture(scope="module")
def sim():
    return Simulation(Occupant("M50", "relaxed").model("seated"))


def test_the_bounds_are_the_constants(sim):
    opt = sim.model.opt
    assert opt[OPT_MAX_DEFORMATION] == C.JOINT_DEFORMATION_LIMIT == 10e-3
    assert opt[OPT_MIN_IAP] == C.IAP_MIN == -101325.0
    assert opt[OPT_MAX_ACCELERATION] == C.BODY_ACCELERATION_LIMIT == pytest.approx(5000 * 9.80665)


#: (output index, value just inside, value just outside, words of the error); kernel joints run from
#: the bottom: 0 L5S1 ... 6 T11T12
CASES = [
    (OUT_COMPRESSION + 3, 9.99e-3, 10.01e-3, "joint L2L3 compressed 10.0 mm, past the disc height of 10 mm"),
    (OUT_COMPRESSION + 0, -9.99e-3, -10.01e-3, "joint L5S1 pulled apart 10.0 mm"),
    (OUT_IAP, -101000.0, -101400.0, "the intra-abdominal pressure fell to -1.014e+05 Pa, below vacuum"),
    (OUT_TORSO_AZ, 49000.0, -49100.0, "the torso accelerated at -4.91e+04 m/s2"),
    (OUT_PELVIS_AZ, -49000.0, 49100.0, "the pelvis accelerated at 4.91e+04 m/s2"),
    (OUT_COMPRESSION + 6, 0.0, math.nan, "the state stopped being finite at joint T11T12"),
    (OUT_FZ + 2, 1e5, math.inf, "the state stopped being finite at joint L3L4"),
]


@pytest.mark.parametrize("index, inside, outside, words", CASES)
def test_each_bound_is_checked_and_named(sim, index, inside, outside, words):
    out = sim.state.out.copy()
    assert not out_of_range(out, sim.model.opt, True)
    out[index] = inside
    assert not out_of_range(out, sim.model.opt, True)
    out[index] = outside
    if index != OUT_FZ + 2:  # a force alone is not checked: it reaches a deformation within a step
        assert out_of_range(out, sim.model.opt, True)
    saved = sim.state.out.copy()
    try:
        sim.state.out[:] = out
        msg = str(sim.range_error(17))
    finally:
        sim.state.out[:] = saved
    assert msg.startswith(f"at t = {sim.state.t:.6g} s (internal step 17) ") and words in msg, msg
    assert msg.endswith("the input is beyond what the model describes")


def test_the_pressure_bound_applies_only_with_the_abdomen():
    bare = Simulation(Occupant("M50", "none", muscles=False, iap=False).model("seated"))
    out = np.array(bare.state.out)
    assert out.shape == (NOUT,)
    out[OUT_IAP] = -2e5
    assert not out_of_range(out, bare.model.opt, False)
    assert out_of_range(out, bare.model.opt, True)
