"""The standing boundary (the activation optimisation's setup, Cox, chapter 3) in a dynamic run:
sacrum fixed, every other body free, gravity; it starts at its static equilibrium and stays there,
and a kick to the torso rings down to the same posture."""
import numpy as np
import pytest

from lumbar_fmu.kernels.layout import IV, NQ, OUT_FZ, T11
from lumbar_fmu.model.occupant import Occupant
from lumbar_fmu.solve.simulation import Simulation


@pytest.fixture(scope="module", params=["relaxed", "tensed"])
def standing(request):
    return Simulation(Occupant("M50", request.param).model("standing"))


def test_standing_at_rest_stays_at_rest(standing):
    sim = standing
    sim.reset()
    q0 = sim.state.y[:NQ].copy()
    assert sim.advance(np.zeros((1, 2)), n_steps=int(0.5 / sim.dt)) == 0
    assert np.max(np.abs(sim.state.y[:NQ] - q0)) < 1e-7  # m, rad: 0.5 s of zero input
    assert np.max(np.abs(sim.out[OUT_FZ:OUT_FZ + 7] - sim.static_out[OUT_FZ:OUT_FZ + 7])) < 1e-3


def test_standing_kick_rings_down(standing):
    sim = standing
    sim.reset()
    q0 = sim.state.y[:NQ].copy()
    sim.state.y[IV + 3 * T11] = 0.05  # the torso pushed forward at 5 cm/s
    from lumbar_fmu.kernels.integrator import prime

    prime(sim.state.y, sim.state.acc, sim.state.out, 0.0, *sim.model.arrays)
    assert sim.advance(np.zeros((1, 2)), n_steps=int(0.1 / sim.dt)) == 0
    moved = abs(sim.state.y[3 * T11] - q0[3 * T11])
    assert moved > 1e-4  # it moved
    assert sim.advance(np.zeros((1, 2)), n_steps=int(3.0 / sim.dt)) == 0
    assert abs(sim.state.y[3 * T11] - q0[3 * T11]) < 0.05 * moved  # and settled back
