"""The force kernel against an independent derivation of the equations of motion (Kane's method in
sympy.physics.mechanics, ``derivation.py``) at random states and velocities: the seated bare spine
(contact closed, lifted off, and with its restraint at the Coulomb limit), the potted spine, the seat
DOF, and the full model with muscles, passive tissue and IAP; the muscle strands against a direct
geometric computation."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from derivation import accelerations, pan_acceleration, strand_forces

from lumbar_fmu.kernels import layout as L
from lumbar_fmu.kernels.dynamics import evaluate
from lumbar_fmu.kernels.strands import apply_strands
from lumbar_fmu.model.assembly import build_model
from lumbar_fmu.solve.equilibrium import static_equilibrium

RTOL = 1e-9


def kernel(model, q, v, drv, drv_acc, seat_state=None, prony=None, act=None):
    acc, out = np.zeros(L.NQ), np.zeros(L.NOUT)
    branch = np.zeros(2 * L.NPRONY)
    if prony is not None:
        branch[0], branch[L.NPRONY] = prony  # one branch per column carries the sum
    act = model.targets if act is None else act
    st = model.seat_state() if seat_state is None else np.asarray(seat_state, float)
    evaluate(q, v, np.asarray(drv, float), drv_acc, act, branch, np.zeros(L.NMC), True, st,
             *model.arrays, acc, out, np.empty(L.NWORK))
    return acc, out


def random_state(model, q0, rng, dx=5e-4, dth=0.01, dv=0.1, dw=0.5):
    scale = np.tile([dx, dx, dth], L.NB) * (model.free > 0)
    vscale = np.tile([dv, dv, dw], L.NB) * (model.free > 0)
    return q0 + rng.normal(0, 1, q0.size) * scale, rng.normal(0, 1, q0.size) * vscale


def assert_close(a, b, rtol=RTOL, what=""):
    err = np.max(np.abs(a - b))
    scale = np.max(np.abs(b))
    assert err <= rtol * scale, f"{what}: max error {err:.3g} against {scale:.3g} ({err / scale:.2g})"


def joint_loads(out):
    return np.column_stack([out[L.OUT_FZ:L.OUT_FZ + L.NJ], out[L.OUT_FX:L.OUT_FX + L.NJ],
                            out[L.OUT_MY:L.OUT_MY + L.NJ]]).ravel()


@pytest.fixture(scope="module")
def seated():
    q, m = static_equilibrium(build_model("M50", "seated"))
    return m, q


@pytest.mark.parametrize("regime", ["contact", "lift-off", "coulomb-limit"])
def test_seated_bare_spine(seated, regime):
    model, q0 = seated
    rng = np.random.default_rng({"contact": 1, "lift-off": 2, "coulomb-limit": 3}[regime])
    for _ in range(4):
        q, v = random_state(model, q0, rng)
        drv = np.array([0.0, 0.0, 0.0, 0.0])
        if regime == "lift-off":
            q[3 * L.SACRUM + 1] += 0.02  # 2 cm above the seat: both contact points open
        if regime == "coulomb-limit":
            drv[3] = 3.0  # the seat pan slides forward at 3 m/s under the pelvis
        a_ref, loads, seat_fz, _ = accelerations(model, q, v, drv, 4.0)
        acc, out = kernel(model, q, v, drv, 4.0)
        assert_close(acc, a_ref, what=f"accelerations ({regime})")
        assert_close(joint_loads(out), loads, what="joint loads")
        assert out[L.OUT_SEAT_FZ] == pytest.approx(seat_fz, rel=RTOL, abs=1e-9)
        if regime == "lift-off":
            assert seat_fz == 0.0


def test_potted_spine():
    q0, model = static_equilibrium(build_model("M50", "potted"))
    rng = np.random.default_rng(4)
    for _ in range(4):
        q, v = random_state(model, q0, rng, dx=3e-4)
        drv = np.array([1e-3, 0.2, 0.0, 0.0])
        q[3 * L.SACRUM + 1] = model.opt[L.OPT_SACRUM_Z0] + drv[0]  # the driven sacrum
        v[3 * L.SACRUM + 1] = drv[1]
        a_ref, loads, _, _ = accelerations(model, q, v, drv, 150.0)
        acc, out = kernel(model, q, v, drv, 150.0)
        assert_close(acc, a_ref, what="accelerations (potted)")
        assert_close(joint_loads(out)[:3 * 6], loads[:3 * 6], what="joint loads (potted)")


@pytest.mark.parametrize("kind", ["cushion", "stroking", "suspension"])
def test_seat_dof(seated, kind):
    rigid, q0 = seated
    # the occupant's equations are the rigid seat's (same contact, the posture-hold rest angles)
    model = dataclasses.replace(build_model("M50", "seated", seat=kind), jl=rigid.jl)
    assert np.array_equal(model.cps, rigid.cps)
    rng = np.random.default_rng(5)
    for s, p in ((-0.01, 0.0), (-0.05, 0.01), (-0.35, 0.30), (0.09, 0.0)):
        q, v = random_state(model, q0, rng)
        q[1::3] += s * (model.free[1::3] > 0)  # the occupant sinks with the pan
        drv = np.array([0.02, -0.3, 0.0, 0.0])
        st = np.array([s, rng.normal(0, 0.5), p, 0.0])
        a_ref, _, seat_fz, _ = accelerations(rigid, q, v, drv, 50.0, seat_state=(s, st[1]))
        acc, out = kernel(model, q, v, drv, 50.0, seat_state=st)
        assert_close(acc, a_ref, what=f"{kind}: body accelerations")
        a_pan = pan_acceleration(model.seat, s, st[1], p, seat_fz, 50.0, model.opt[L.OPT_G])
        assert out[L.OUT_SEAT_ACC] == pytest.approx(a_pan, rel=RTOL, abs=1e-9), (kind, s)


def test_full_model_muscles_tissue_iap():
    model = build_model("M50", "seated", muscles=True, iap=True, activation=np.full(11, 0.05))
    q0, model = static_equilibrium(model)
    rng = np.random.default_rng(6)
    for _ in range(3):
        q, v = random_state(model, q0, rng, dx=3e-4, dth=0.005)
        act = rng.uniform(0, 1, L.NG)
        prony = rng.normal(0, 50.0, 2)
        drv = np.array([0.0, 0.1, 0.0, 0.0])
        a_ref, loads, _, p_ref = accelerations(model, q, v, drv, 10.0, prony=prony, act=act)
        acc, out = kernel(model, q, v, drv, 10.0, prony=prony, act=act)
        # the strands' exp() is a polynomial good to 1e-9 relative (kernels.strands.exp_near_zero)
        assert_close(acc, a_ref, 1e-8, what="accelerations (full model)")
        assert_close(joint_loads(out), loads, 1e-8, what="joint loads (full model)")
        assert out[L.OUT_IAP] == pytest.approx(p_ref, rel=1e-8)


def test_strand_forces_direct_geometry():
    model = build_model("M50", "seated", muscles=True, iap=True, activation=np.full(11, 0.3))
    q0 = model.q_ref
    rng = np.random.default_rng(7)
    for _ in range(5):
        q, v = random_state(model, q0, rng, dx=2e-3, dth=0.03, dv=0.3, dw=2.0)
        act = rng.uniform(0, 1, L.NG)
        gen, groups, wall = strand_forces(model, q, v, act)
        work = np.concatenate([np.cos(q[2::3]), np.sin(q[2::3])])
        cache = np.zeros(L.NMC)
        t_abd = apply_strands(q, v, work, model.strands, model.mus, act, cache)
        assert_close(cache[:L.NQ], gen, 1e-8, what="strand generalized forces")
        assert_close(cache[L.NQ:L.NQ + L.NG], groups, 1e-8, what="group tensions")
        assert t_abd == pytest.approx(wall, rel=1e-8)
        assert np.all(groups >= 0)
