"""Seat models against physics: the stroking seat's load limit, energy and end stop; suspension
transmissibility against the single-DOF closed form; cushion bottoming; lift-off and landing; the
coupled Numba solve against the SciPy reference; bad seat parameters."""
import math

import numpy as np
import pytest

from lumbar_fmu.experiments.pulses import parse_pulse
from lumbar_fmu.experiments.seated import run
from lumbar_fmu.kernels.layout import (
    J_T12L1, OUT_BOTTOM, OUT_EABS, OUT_FZ, OUT_SEAT_FEL, OUT_SEAT_FZ, OUT_SEAT_S, OUT_STROKE,
)
from lumbar_fmu.model.assembly import design_occupant_mass
from lumbar_fmu.model.occupant import Occupant
from lumbar_fmu.solve.reference import integrate
from seats.alone import O_PAN_AZ, SeatAlone
from seats.elements import element_force
from seats.parameters import SP_LIMIT, SP_STROKE, SeatError
from seats.parameters import STANDARD_GRAVITY as GRAVITY
from seats.parameters import seat_parameters as _seat_parameters
from seats.parameters import values as _values

OCCUPANT_SEAT_MASS = design_occupant_mass()


def seat_parameters(kind, **kw):
    return _seat_parameters(kind, OCCUPANT_SEAT_MASS, **kw)


def values(kind, **kw):
    return _values(kind, OCCUPANT_SEAT_MASS, **kw)

FAA_ROTORCRAFT = "faa-27.562-b1"  # 30 g, 31 ms rise: strokes the default crash seat


def test_occupant_seat_mass_is_the_models():
    # the seats' default effective/sprung masses assume the M50 occupant model's seat-borne mass
    m = Occupant("M50", "relaxed").model("seated").total_mass
    assert OCCUPANT_SEAT_MASS == pytest.approx(m, abs=0.01)


# -- stroking seat -------------------------------------------------------------------------------
def test_stroking_seat_caps_the_load_and_absorbs_force_times_stroke():
    r = run(FAA_ROTORCRAFT, seat="stroking")
    limit = seat_parameters("stroking")[SP_LIMIT]
    assert limit == pytest.approx(14.5 * GRAVITY * (OCCUPANT_SEAT_MASS + 12.0))
    f = r.rec[:, OUT_SEAT_FEL]
    p = r.rec[:, OUT_STROKE]
    stroking = np.diff(p) > 0.0
    assert stroking.sum() > 50, "the 30 g pulse must stroke the 14.5 g seat"
    assert p[-1] < 0.30, "it must not reach the end stop"
    # while it strokes the absorber sits at its limit load (return mapping: exactly, to rounding)
    np.testing.assert_allclose(f[1:][stroking], limit, rtol=1e-9)
    assert f.max() <= limit * (1 + 1e-9)
    # absorbed energy = integral of the element force over the stroke increments
    work = float(np.sum(f[1:] * np.diff(p)))
    assert r.rec[-1, OUT_EABS] == pytest.approx(work, rel=1e-9)
    assert r.rec[-1, OUT_EABS] == pytest.approx(limit * p[-1], rel=1e-9)
    # and the seat spares the spine: below the rigid seat's T12/L1 peak for the same floor pulse
    assert r.t12l1_peak < run(FAA_ROTORCRAFT, seat="rigid").t12l1_peak


def test_stroking_seat_end_stop_engages_when_the_stroke_runs_out():
    stroke = 0.04
    r = run(FAA_ROTORCRAFT, seat="stroking", seat_params={"stroke": stroke})
    limit = seat_parameters("stroking")[SP_LIMIT]
    p = r.rec[:, OUT_STROKE]
    assert p.max() == pytest.approx(stroke, rel=1e-12), "the absorber strokes to its travel and no further"
    assert r.rec[-1, OUT_EABS] == pytest.approx(limit * stroke, rel=1e-9)
    # past the travel the stop carries the load: the seat force rises above the limit load
    assert r.rec[:, OUT_SEAT_FEL].max() > 1.2 * limit
    assert -r.rec[:, OUT_SEAT_S].min() > stroke
    assert r.rec[:, OUT_BOTTOM].max() == 1.0
    assert r.to_json()["seat"]["bottomed"] is True
    assert any("end stop" in w for w in r.warnings())
    free = run(FAA_ROTORCRAFT, seat="stroking")
    assert r.t12l1_peak > free.t12l1_peak, "hitting the stop loads the spine more than stroking freely"


# -- suspension seat: transmissibility of a rigid mass on it ------------------------------------------
@pytest.mark.parametrize("r_freq", [0.5, 0.8, 1.0, 1.25, 2.0])
def test_suspension_transmissibility_matches_single_dof(r_freq):
    v = values("suspension")
    pan = v["pan_mass"]
    payload = v["sprung_mass"] - pan  # a rigid mass making the sprung mass the design one
    zeta, fn = v["damping_ratio"], v["natural_frequency"]
    seat = SeatAlone("suspension", payload=payload)
    f = r_freq * fn
    w = 2 * math.pi * f
    amp = 0.05 * GRAVITY  # small: the pan stays far inside its travel (no end stop)
    t_end = 4.0 + 10.0 / f  # transients decay as exp(-zeta wn t): e^-22 after 4 s
    t = np.arange(0.0, t_end, 5e-4)
    out = seat.run(t, amp * np.sin(w * t))
    tail = t > 4.0
    # amplitude of the steady response by a least-squares fit at the driving frequency
    basis = np.column_stack([np.sin(w * t[tail]), np.cos(w * t[tail])])
    coef, *_ = np.linalg.lstsq(basis, out[tail, O_PAN_AZ], rcond=None)
    measured = math.hypot(*coef) / amp
    two_zr = 2 * zeta * r_freq
    analytic = math.sqrt((1 + two_zr ** 2) / ((1 - r_freq ** 2) ** 2 + two_zr ** 2))
    assert measured == pytest.approx(analytic, rel=2e-3)


# -- cushion -------------------------------------------------------------------------------------
def test_cushion_bottoms_out_with_a_finite_force():
    r = run(FAA_ROTORCRAFT, seat="cushion")
    v = values("cushion")
    sp = seat_parameters("cushion")
    assert r.status == 0 and np.all(np.isfinite(r.rec))
    x = -r.rec[:, OUT_SEAT_S]
    assert x.max() > v["bottom_strain"] * v["thickness"], "30 g bottoms the default cushion"
    assert r.rec[:, OUT_BOTTOM].max() == 1.0
    # no penetration blow-up: the occupant stays on the pan side of the bottomed foam, and the
    # force is the finite one of the element law at the deepest point
    assert x.max() < v["thickness"]
    k = int(np.argmax(x))
    f_law = element_force(sp, r.rec[k, OUT_SEAT_S], 0.0, 0.0)
    assert r.rec[:, OUT_SEAT_FEL].max() < 2.0 * f_law
    assert r.to_json()["seat"]["peak_seat_force_N"] == pytest.approx(r.rec[:, OUT_SEAT_FEL].max(), rel=1e-9)
    assert r.to_json()["seat"]["bottomed"] is True


def test_cushion_static_sink_is_the_foam_law():
    # at rest the cushion carries the occupant and its top: the static displacement solves the law
    r = run("halfsine:0.001g:10ms", seat="cushion", duration=0.05)
    sp = seat_parameters("cushion")
    s0 = r.static[OUT_SEAT_S]
    load = (OCCUPANT_SEAT_MASS + values("cushion")["pan_mass"]) * GRAVITY
    assert element_force(sp, s0, 0.0, 0.0) == pytest.approx(load, rel=1e-3)
    assert -s0 == pytest.approx(0.0128, abs=0.001)  # ~16 % strain of the 8 cm cushion


# -- lift-off and landing ------------------------------------------------------------------------
@pytest.mark.parametrize("seat", ["rigid", "cushion", "stroking", "suspension"])
def test_occupant_lifts_off_and_lands_without_blow_up(seat):
    # the floor drops away at 2 g for 100 ms: the occupant (held down by gravity only) leaves the
    # seat, falls, lands on the seat moving down at constant speed, and settles
    r = run("halfsine:-2g:100ms", seat=seat, duration=1.0)
    assert r.status == 0 and np.all(np.isfinite(r.rec))
    fz = r.rec[:, OUT_SEAT_FZ]
    airborne = np.where(fz <= 0.0)[0]
    assert airborne.size > 0
    t_off, t_land = r.time[airborne[0]], r.time[airborne[-1] + 1]
    assert t_off < 0.07 and 0.15 < t_land < 0.35
    assert (fz[airborne[-1] + 1:] > 0).mean() > 0.9, "after landing the occupant stays on the seat"
    # landing at ~1.3 m/s relative speed: a real but bounded load, then back to rest
    assert r.static[OUT_FZ + J_T12L1] < r.t12l1_peak < 4000.0
    assert fz[-1] == pytest.approx(r.static[OUT_SEAT_FZ], rel=0.1)


# -- the coupled solve against the SciPy reference -----------------------------------------------
@pytest.mark.parametrize("seat", ["stroking", "suspension", "cushion"])
def test_coupled_seat_matches_reference(seat):
    p = parse_pulse(FAA_ROTORCRAFT)
    model = Occupant("M50", "none", False, False).model("seated", seat=seat)
    ref = integrate(model, lambda t: float(p.az(t)), lambda t: 0.0, 0.12, rtol=1e-9, atol=1e-11)
    nb = run(p, activation="none", muscles=False, iap=False, seat=seat, duration=0.12)
    assert nb.t12l1_peak == pytest.approx(ref.peak_fz[J_T12L1], rel=0.002)
    assert nb.rec[:, OUT_SEAT_S].min() == pytest.approx(ref.out[:, OUT_SEAT_S].min(), rel=0.002)
    assert nb.rec[:, OUT_STROKE].max() == pytest.approx(ref.out[:, OUT_STROKE].max(), rel=0.002, abs=1e-9)


def test_coupled_seat_halving_step():
    a = run(FAA_ROTORCRAFT, seat="suspension", dt=50e-6)
    b = run(FAA_ROTORCRAFT, seat="suspension", dt=25e-6)
    assert a.t12l1_peak == pytest.approx(b.t12l1_peak, rel=1e-3)


# -- bad seat parameters -------------------------------------------------------------------------
def test_bad_seat_parameters_are_rejected_with_the_range():
    with pytest.raises(SeatError, match=r"limit_load_g = 50.0 outside the accepted range 2-40"):
        run(FAA_ROTORCRAFT, seat="stroking", seat_params={"limit_load_g": 50})
    with pytest.raises(SeatError, match=r"has no parameter 'spring'.*natural_frequency"):
        run(FAA_ROTORCRAFT, seat="suspension", seat_params={"spring": 1e4})
    with pytest.raises(SeatError, match=r"thickness = nan m outside"):
        run(FAA_ROTORCRAFT, seat="cushion", seat_params={"thickness": float("nan")})
    with pytest.raises(SeatError, match=r"unknown seat 'chair': accepted rigid, cushion"):
        run(FAA_ROTORCRAFT, seat="chair")
    with pytest.raises(SeatError, match="is not a number"):
        run(FAA_ROTORCRAFT, seat="cushion", seat_params={"modulus": "soft"})
    with pytest.raises(ValueError, match="limit load .* is below the static load"):
        run(FAA_ROTORCRAFT, seat="stroking", seat_params={"limit_load_g": 2.0, "effective_mass": 10.0})
    with pytest.raises(SeatError, match="payload"):
        SeatAlone("rigid", payload=-1.0)
    assert seat_parameters("stroking")[SP_STROKE] == 0.30


@pytest.mark.parametrize("seat", ["rigid", "cushion", "stroking", "suspension"])
def test_seat_and_occupant_start_at_rest(seat):
    # zero input: seat and occupant start in static equilibrium, no start-up transient (> 1 %)
    r = run("halfsine:0g:10ms", seat=seat, duration=0.5)
    for col in (OUT_FZ + J_T12L1, OUT_SEAT_FZ):
        h = r.rec[:, col]
        assert np.max(np.abs(h - r.static[col])) <= 0.01 * abs(r.static[col]), col
    s = r.rec[:, OUT_SEAT_S]
    assert np.ptp(s) <= 1e-6 + 0.01 * abs(r.static[OUT_SEAT_S])
    assert r.rec[:, OUT_STROKE].max() == 0.0
