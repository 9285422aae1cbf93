"""Static equilibrium at rest: the occupant starts in equilibrium and stays flat at zero input."""
import numpy as np
import pytest

from lumbar_fmu.errors import EquilibriumError
from lumbar_fmu.experiments.seated import run
from lumbar_fmu.kernels.layout import JOINT_NAMES, NJ, OUT_FX, OUT_FZ, OUT_SEAT_FZ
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


@pytest.mark.parametrize("subject", ["M50", "F50"])
def test_t11t12_carries_the_weight_above_it(subject):
    # the bare seated spine at rest: T11 (with the upper torso) hangs on T11/T12 alone (no tie, no
    # strand reaches it; the postural spring carries moment only), so the joint's force, resolved
    # from its joint-frame loads Fz, Fx, is the weight of that body, straight up
    import math

    from lumbar_fmu.kernels.layout import JG_ALPHA, T11, T12

    q, model = static_equilibrium(build_model(subject, "seated"))
    out = Simulation(model).static_out
    j = JOINT_NAMES.index("T11T12")
    fz, fx = out[OUT_FZ + j], out[OUT_FX + j]
    beta = q[3 * T12 + 2] + model.jg[j, JG_ALPHA]
    fwx = fz * math.sin(beta) - fx * math.cos(beta)
    fwz = fz * math.cos(beta) + fx * math.sin(beta)
    weight = model.mass[3 * T11] * C.GRAVITY
    assert fwz == pytest.approx(weight, rel=1e-9)
    assert abs(fwx) <= 1e-9 * weight
    # and the JSON's static block reports that state: the run's first recorded row
    r = run("halfsine:0g:10ms", subject=subject, activation="none", muscles=False, iap=False, duration=0.01)
    assert r.to_json()["static"]["T11T12"]["Fz"] == pytest.approx(fz, rel=1e-12)


def test_unstable_posture_is_reported():
    # without the postural stiffness and with the study's 6.77 N m/deg at every level the bare spine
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


def test_a_body_that_cannot_rest_without_muscle_rests_with_its_own_state():
    # the torso CG 4 cm behind its nominal place: neither the relaxed state nor no activation at all
    # holds the seated occupant; its own optimised state does, the IAP baseline then taken at that
    # activation (933 Pa at rest)
    from lumbar_fmu.experiments.activation import optimise
    from lumbar_fmu.kernels.layout import OUT_BACK_FN, OUT_IAP
    from lumbar_fmu.model.occupant import Occupant
    from lumbar_fmu.model.study_parameters import model_parameters
    from lumbar_fmu.solve.tangent import forces_and_outputs

    joints, muscles, body = model_parameters({"torsox": -0.04})
    named = Occupant("M50", "relaxed").model("seated", joints=joints, muscle_params=muscles, body=body,
                                            backrest=False)
    with pytest.raises(EquilibriumError):
        static_equilibrium(named)
    # against a backrest it leans on it instead (solve.equilibrium.leaning)
    leaning = Occupant("M50", "relaxed").model("seated", joints=joints, muscle_params=muscles, body=body)
    q_lean, m_lean = static_equilibrium(leaning)
    assert forces_and_outputs(m_lean, q_lean)[1][OUT_BACK_FN] > 0.0
    state = optimise("M50", "relaxed", muscles, body=body, joints=joints)
    own = Occupant("M50", list(state.activations)).model("seated", joints=joints, muscle_params=muscles, body=body)
    q, solved = static_equilibrium(own)
    f, out = forces_and_outputs(solved, q)
    assert np.max(np.abs(f[solved.free > 0])) < 1e-6
    assert out[OUT_IAP] == pytest.approx(C.IAP_BASELINE, rel=1e-6)
    assert np.max(np.abs(q[5:3 * 8:3])) < 0.05  # the lumbar pitches stay near the posture (rad)
