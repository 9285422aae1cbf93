"""Convergence order of the integrator measured from three step sizes, and the default step
against the integrator's stability limit.

The error at step h is estimated from the runs at h, h/2 and h/4 (Richardson): e(h) = max |y_h -
y_{h/2}| over the T12/L1 force history on the coarse grid, and the order is log2(e(h) / e(h/2)).
Velocity Verlet is second order: the bare spine (potted and seated) must show it. The full model
evaluates its muscle strands every second step and holds their forces in between (the multirate of
``constants.MUSCLE_UPDATE_EVERY``): a first-order error, small at the default step."""
import numpy as np
import pytest

from lumbar_fmu.experiments.potted import sacral_displacement
from lumbar_fmu.experiments.seated import run
from lumbar_fmu.model.assembly import build_model
from lumbar_fmu.parameters import constants as C
from lumbar_fmu.parameters.constants import STEP_SAFETY as SAFETY
from lumbar_fmu.solve.timestep import critical_step


def _order(histories):
    """(errors, orders) of three (time, T12/L1 force) histories at h, h/2, h/4."""
    t0 = histories[0][0]
    ys = [np.interp(t0, t, y) for t, y in histories]
    e = [float(np.max(np.abs(ys[i] - ys[i + 1]))) for i in range(2)]
    return e, np.log2(e[0] / e[1])


def _seated(dt, **kw):
    r = run("halfsine:10g:100ms", dt=dt, duration=0.2, **kw)
    return r.time, r.joint("T12L1")


def test_potted_spine_is_second_order():
    dt = C.DEFAULT_DT["potted"]
    runs = [sacral_displacement("subfailure", dt=h) for h in (dt, dt / 2, dt / 4)]
    e, order = _order([(r.time, r.fz[:, 5]) for r in runs])
    print(f"potted: errors {e} N, order {order:.2f}")
    assert order >= 1.8
    assert e[0] < 1e-4 * runs[0].t12l1_peak


def test_seated_bare_spine_is_second_order():
    dt = C.DEFAULT_DT["seated"]
    e, order = _order([_seated(h, activation="none", muscles=False, iap=False) for h in (dt, dt / 2, dt / 4)])
    print(f"seated bare: errors {e} N, order {order:.2f}")
    assert order >= 1.8
    assert e[0] < 1e-5 * 2000.0


def test_full_model_is_first_order_with_a_small_error():
    # the strands' zero-order hold over MUSCLE_UPDATE_EVERY steps makes the full model first order
    assert C.MUSCLE_UPDATE_EVERY == 2
    dt = C.DEFAULT_DT["seated"]
    hist = [_seated(h) for h in (dt, dt / 2, dt / 4)]
    e, order = _order(hist)
    print(f"seated full: errors {e} N, order {order:.2f}")
    assert 0.8 <= order < 1.8
    assert e[0] < 1e-4 * np.max(hist[0][1])  # 50 us: within 0.01 % of the peak


@pytest.mark.parametrize("subject", ["M50", "F50", "F85"])
@pytest.mark.parametrize("boundary", ["seated", "potted", "standing"])
@pytest.mark.parametrize("muscles", [False, True])
def test_default_step_within_stability_limit(subject, boundary, muscles):
    kw = dict(muscles=True, iap=True, activation=[0.5] * 11) if muscles else {}
    crit = critical_step(build_model(subject, boundary, **kw))
    assert C.DEFAULT_DT[boundary] <= SAFETY * crit * 1.0001


def test_beyond_the_critical_step_the_integrator_diverges():
    # the stability limit is real: 10 % past the critical step of the potted spine, it blows up
    h = 1.1 * critical_step(build_model("M50", "potted"))
    r = sacral_displacement("subfailure", dt=h)
    assert r.status > 0 or not np.all(np.abs(r.fz) < 1e6)
