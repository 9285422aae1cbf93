"""Musculature (Cox, chapter 3): Hill element, activation dynamics, moment arms, IAP,
activation states and their optimisation."""
import math

import numpy as np
import pytest

from lumbar_fmu.errors import ActivationError
from lumbar_fmu.experiments.activation import optimise
from lumbar_fmu.experiments.seated import run
from lumbar_fmu.kernels.layout import (
    GROUPS, IACT, J_T12L1, NG, NMC, NQ, NWORK, OUT_FZ, OUT_IAP, SACRUM, T11,
)
from lumbar_fmu.kernels.strands import apply_strands, force_length, force_velocity, hill_force, passive_force_length
from lumbar_fmu.model.muscles import moment_arms, muscle_parameters
from lumbar_fmu.model.occupant import Occupant
from lumbar_fmu.parameters import constants as C
from lumbar_fmu.parameters.activation_states import activation_targets
from lumbar_fmu.parameters.tables import read_table
from lumbar_fmu.solve.simulation import Simulation

EXTENSORS = [g for g, r in ((r["group"], r) for r in read_table("muscle_groups")) if r["role"] == "extensor"]
FLEXORS = [g for g, r in ((r["group"], r) for r in read_table("muscle_groups")) if r["role"] == "flexor"]


def _reference_strand_forces(model, act):
    """Group tensions at the reference posture, at rest, with activations ``act``."""
    q = model.q_ref
    work = np.zeros(NWORK)
    work[:9] = np.cos(q[2::3])
    work[9:] = np.sin(q[2::3])
    cache = np.zeros(NMC)
    apply_strands(q, np.zeros(NQ), work, model.strands, model.mus, np.asarray(act, float), cache)
    return cache[NQ:NQ + NG]


def test_full_activation_at_optimal_length_gives_pcsa_sigma():
    # at the reference posture every strand sits at its optimal length: F = PCSA sigma_max (both sides)
    model = Occupant("M50", "none").model("seated")
    tension = _reference_strand_forces(model, np.ones(NG))
    pcsa = {r["group"]: float(r["pcsa_cm2"]) * 1e-4 for r in read_table("muscle_groups")}
    for g, f in zip(GROUPS, tension):
        assert f == pytest.approx(2 * pcsa[g] * C.SIGMA_MAX, rel=1e-9), g
    # and it scales linearly with activation, with no passive force at the optimal length
    half = _reference_strand_forces(model, np.full(NG, 0.5))
    assert np.allclose(half, 0.5 * tension, rtol=1e-12)
    assert np.allclose(_reference_strand_forces(model, np.zeros(NG)), 0.0, atol=1e-12)


def test_force_length_and_velocity_limits():
    sk, fvml, fvsh = C.FL_SHAPE_SK, C.FV_MAX_LENGTHENING, C.FV_SHAPE
    assert force_length(1.0, sk) == 1.0
    assert force_length(1.0 + sk, sk) == pytest.approx(math.exp(-1.0), rel=1e-9)
    assert force_length(1.2, sk) == pytest.approx(force_length(0.8, sk))
    assert force_velocity(0.0, fvml, fvsh) == 1.0
    assert force_velocity(-1.0, fvml, fvsh) == 0.0          # vmax shortening: no force
    assert force_velocity(-2.0, fvml, fvsh) == 0.0
    assert force_velocity(1e9, fvml, fvsh) == pytest.approx(fvml, rel=1e-6)  # lengthening plateau
    v = np.linspace(-1.0, 20.0, 400)
    fv = np.array([force_velocity(x, fvml, fvsh) for x in v])
    assert np.all(np.diff(fv) >= 0) and np.all(fv <= fvml)
    # Hill hyperbola at half vmax: (1 - 0.5)/(1 + 0.5/0.3)
    assert force_velocity(-0.5, fvml, fvsh) == pytest.approx(0.5 / (1 + 0.5 / 0.3))
    assert passive_force_length(1.0, C.FPE_KPE, C.FPE_E0) == 0.0
    assert passive_force_length(1.0 + C.FPE_E0, C.FPE_KPE, C.FPE_E0) == pytest.approx(1.0)
    mus = muscle_parameters(np.zeros(NG))
    assert hill_force(1.0, -1.5, 1.0, mus) == 0.0            # a muscle never pushes


#: first-order activation dynamics, Cox, Table 5: 15 ms up, 40 ms down
TAU_ACT_STUDY, TAU_DEACT_STUDY = 0.015, 0.040


def test_activation_time_constants():
    # step of the target 0 -> 1: a(t) = 1 - exp(-t/15 ms); then 1 -> 0: a(t) = a1 exp(-t/40 ms),
    # sampled at 5 ms intervals of the simulated response and fitted for its time constant
    step = np.zeros(NG)
    step[0] = 1.0
    sim = Simulation(Occupant("M50", "none").model("potted"))
    model = sim.model.with_targets(step)
    sim.model = model
    every = int(round(0.005 / sim.dt))
    rise = []
    for _ in range(6):
        sim.advance(np.zeros((1, 2)), n_steps=every)
        rise.append(sim.state.y[IACT])
    t = 0.005 * np.arange(1, 7)
    tau_up = -t / np.log(1.0 - np.array(rise))
    assert np.allclose(tau_up, TAU_ACT_STUDY, rtol=1e-9), tau_up
    sim.advance(np.zeros((1, 2)), n_steps=40 * every)
    a1 = sim.state.y[IACT]
    sim.model = model.with_targets(np.zeros(NG))
    fall = []
    for _ in range(6):
        sim.advance(np.zeros((1, 2)), n_steps=every)
        fall.append(sim.state.y[IACT])
    tau_down = -t / np.log(np.array(fall) / a1)
    assert np.allclose(tau_down, TAU_DEACT_STUDY, rtol=1e-9), tau_down


def test_moment_arms_about_l3l4():
    model = Occupant("M50", "relaxed").model("seated")
    cg = model.q_ref.reshape(-1, 3)[:, :2]
    from lumbar_fmu.parameters.tables import read_table as rt

    l3l4 = [np.array([float(r["x"]), float(r["z"])]) for r in rt("spine_geometry") if r["name"] == "L3L4"][0]
    arms = moment_arms(model.strands, cg, l3l4)
    # erector spinae and multifidus: several cm posterior, 4-7 cm (McGill, Patt and Norman 1988;
    # Bogduk, Macintosh and Pearcy 1992)
    for g in ("LUMULT", "LOPLU", "ILPLU", "LOPTH", "ILPTH"):
        assert 0.04 <= arms[g] <= 0.07, (g, arms[g])
    # rectus abdominis 8-12 cm anterior (McGill et al. 1988; Jorgensen et al. 2001)
    assert -0.12 <= arms["RECTABD"] <= -0.08, arms["RECTABD"]
    # psoas: small, within 2.5 cm (Santaguida and McGill 1995: about 1-2 cm at L3/L4)
    assert abs(arms["PSOAS"]) <= 0.025, arms["PSOAS"]


def test_iap_at_rest_equals_baseline():
    for boundary in ("seated", "standing", "potted"):
        sim = Simulation(Occupant("M50", "none").model(boundary))
        assert sim.static_out[OUT_IAP] == pytest.approx(C.IAP_BASELINE, abs=1e-6)
    # abdominal tension raises it: tensed above relaxed
    relaxed = Simulation(Occupant("M50", "relaxed").model("seated")).static_out[OUT_IAP]
    tensed = Simulation(Occupant("M50", "tensed").model("seated")).static_out[OUT_IAP]
    assert relaxed == pytest.approx(C.IAP_BASELINE, rel=0.1)
    assert tensed > relaxed + 3000.0


def test_relaxed_seated_torso_within_3mm_over_1s():
    r = run("halfsine:0g:10ms", activation="relaxed", duration=1.0)
    sim = Simulation(Occupant("M50", "relaxed").model("seated"))
    q, ref = sim.q_static, sim.model.q_ref
    dx0 = (q[3 * T11] - q[3 * SACRUM]) - (ref[3 * T11] - ref[3 * SACRUM])
    assert abs(dx0) <= 3e-3
    # and it stays put: the run's loads stay at their static values
    fz = r.joint("T12L1")
    assert np.max(np.abs(fz - fz[0])) < 1e-6 * abs(fz[0])


def test_relaxed_model_carries_less_spinal_load_than_bare_spine():
    # the study's finding: with IAP and passive tissue the relaxed model carries less compression
    bare = run("halfsine:10g:100ms", activation="none", muscles=False, iap=False)
    relaxed = run("halfsine:10g:100ms", activation="relaxed")
    assert relaxed.t12l1_peak < bare.t12l1_peak
    assert relaxed.iap.max() > C.IAP_BASELINE


@pytest.fixture(scope="module")
def m50_states():
    return {s: optimise("M50", s) for s in ("relaxed", "tensed")}


def test_optimised_relaxed_state(m50_states):
    r = m50_states["relaxed"].to_json()
    a = np.array(list(r["activations"].values()))
    assert r["constraints"]["met"]
    assert np.all(a >= 0.001 - 1e-12) and np.all(a <= 0.25)
    assert np.max(a) <= 0.02  # all small, like the study's (max 0.019)
    ext = np.mean([r["activations"][g] for g in EXTENSORS])
    flex = np.mean([r["activations"][g] for g in FLEXORS])
    assert ext >= flex - 1e-9


def test_optimised_tensed_state_is_co_contraction(m50_states):
    r = m50_states["tensed"].to_json()
    assert r["constraints"]["met"]
    assert abs(r["torso_dx_mm"]) <= 3.0 + 1e-6 and r["T12L1_compression_N"] <= 5237.0
    acts = r["activations"]
    assert all(acts[g] >= 0.9 for g in EXTENSORS)            # extensors near full
    assert sum(acts[g] >= 0.9 for g in FLEXORS) >= 2          # antagonist flexors active too
    assert r["sum_muscle_force_N"] > 20 * m50_states["relaxed"].to_json()["sum_muscle_force_N"]


def test_shipped_female_states_are_what_the_optimiser_finds():
    r = optimise("F85", "relaxed")
    shipped = activation_targets("relaxed", "F85")
    assert np.allclose(r.activations, shipped, atol=2e-4)
    # F85 needs its extensors: the character of the study's relaxed state
    acts = dict(zip(GROUPS, r.activations))
    assert max(acts[g] for g in EXTENSORS) > max(acts[g] for g in FLEXORS)


def test_study_states_are_available():
    assert activation_targets("relaxed-study")[GROUPS.index("LOPTH")] == pytest.approx(0.019)
    assert activation_targets("tensed-study")[GROUPS.index("LUMULT")] == pytest.approx(1.0)


@pytest.mark.parametrize("state,match", [
    ("sleepy", "unknown activation state"),
    ([0.1] * 10, "needs 11 values"),
    ([0.1] * 10 + [1.2], "outside the accepted range 0-1"),
    ([0.1] * 10 + [-0.1], "outside the accepted range 0-1"),
    ([0.1] * 10 + [float("nan")], "outside the accepted range 0-1"),
    ({"NOPE": 0.1}, "unknown muscle groups"),
])
def test_bad_activations_rejected(state, match):
    with pytest.raises(ActivationError, match=match):
        activation_targets(state)


def test_activation_needs_muscles():
    with pytest.raises(ActivationError, match="needs the musculature"):
        run("halfsine:5g:50ms", activation="relaxed", muscles=False)


def test_custom_activation_runs():
    r = run("halfsine:5g:50ms", activation={"LUMULT": 0.2, "RECTABD": 0.1})
    assert r.activation == "custom"
    assert r.to_json()["muscles"]["LUMULT"]["activation"] == pytest.approx(0.2)
    assert r.to_json()["muscles"]["LUMULT"]["static_N"] > 100.0


def test_tensed_static_t12l1_compression():
    sim = Simulation(Occupant("M50", "tensed").model("seated"))
    relaxed = Simulation(Occupant("M50", "relaxed").model("seated"))
    assert sim.static_out[OUT_FZ + J_T12L1] > 5 * relaxed.static_out[OUT_FZ + J_T12L1]
    assert sim.static_out[OUT_FZ + J_T12L1] < 5237.0
