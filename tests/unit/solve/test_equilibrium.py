"""Static equilibrium at rest: the occupant starts in equilibrium and stays flat at zero input."""
import numpy as np
import pytest

from lumbar_fmu.errors import EquilibriumError
from lumbar_fmu.experiments.seated import run
from lumbar_fmu.kernels.layout import JOINT_NAMES, NJ, OUT_FZ, OUT_SEAT_FZ
from lumbar_fmu.model.assembly import build_model
from lumbar_fmu.parameters import constants as C
from lumbar_fmu.solve.equilibrium import static_equilibrium
from lumbar_fmu.solve.simulation import Simulation
from lumbar_fmu.solve.tangent import generalized_forces


@pytest.mark.parametrize("subject", ["M50", "F50", "F85"])
def test_equilibrium_residual_and_seat_reaction(subject):
    model = build_model(subject, "seated")
    q, solved = static_equilibrium(model)
    f = generalized_forces(solved, q)
    assert np.max(np.abs(f[model.free > 0])) < 1e-6  # N, N m
    sim = Simulation(model)
    # the seat carries the whole weight of the occupant model
    assert sim.static_out[OUT_SEAT_FZ] == pytest.approx(model.total_mass * C.GRAVITY, rel=1e-9)
    # every joint is in compression under gravity; the torso weight at least reaches T11/T12
    fz = sim.static_out[OUT_FZ:OUT_FZ + NJ]
    assert np.all(fz > 0)
    torso_weight = C.TORSO_MASS * solved.subject.mass * C.GRAVITY
    assert fz[JOINT_NAMES.index("T11T12")] > 0.9 * torso_weight


@pytest.mark.parametrize("subject", ["M50", "F85"])
def test_zero_input_stays_flat(subject):
    # 1 s at zero input: no start-up transient above 1 % of the static load at any joint
    r = run("halfsine:0g:10ms", subject=subject, duration=1.0)
    static = r.static[OUT_FZ:OUT_FZ + NJ]
    hist = r.rec[:, OUT_FZ:OUT_FZ + NJ]
    dev = np.max(np.abs(hist - static), axis=0)
    assert np.all(dev < 0.01 * np.abs(static)), dev / np.abs(static)
    assert r.peak["T12L1"]["Fz"] == pytest.approx(static[JOINT_NAMES.index("T12L1")], rel=0.01)


def test_static_values_in_json_match_t0():
    r = run("halfsine:5g:50ms")
    js = r.to_json()
    for name, v in js["static"].items():
        assert v["Fz"] == pytest.approx(r.joint(name, "Fz")[0])


def test_unstable_posture_is_reported():
    # without the postural stiffness and with the brief's 6.77 N m/deg at every level the bare spine
    # cannot hold the torso: the solver must say so rather than return a posture
    import dataclasses

    from lumbar_fmu.kernels.layout import JL_KB, JL_KB0, OPT_POSTURE_K

    model = build_model("M50", "seated")
    jl = model.jl.copy()
    kb = C.K_BEND_NM_PER_DEG / C.DEG
    jl[1:, JL_KB] = kb
    jl[1:, JL_KB0] = kb
    opt = model.opt.copy()
    opt[OPT_POSTURE_K] = 0.0
    with pytest.raises(EquilibriumError, match="unstable"):
        static_equilibrium(dataclasses.replace(model, jl=jl, opt=opt))
