"""Property-based: any pulse within the documented input bounds (|az| up to 500 g, 1-200 ms, any
subject and seat) gives finite, bounded outputs, or a ModelRangeError naming when and what left the
model's valid range. Never a blow-up reported as a result."""
from __future__ import annotations

import json

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lumbar_fmu import run
from lumbar_fmu.analysis.summary import json_text
from lumbar_fmu.errors import ModelRangeError
from lumbar_fmu.kernels.layout import OUT_COMPRESSION
from lumbar_fmu.parameters import constants as C

peaks = st.one_of(st.floats(-500.0, 500.0), st.sampled_from([500.0, -500.0, 100.0, 60.0]))
durations = st.one_of(st.floats(1.0, 200.0), st.sampled_from([1.0, 200.0]))


@st.composite
def pulses(draw) -> str:
    g, ms = draw(peaks), draw(durations)
    if draw(st.booleans()):
        return f"halfsine:{g!r}g:{ms!r}ms"
    return f"triangle:{g!r}g:{draw(st.floats(0.0, 1.0)) * ms!r}ms:{ms!r}ms"


@settings(max_examples=80, derandomize=True, database=None, deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(pulse=pulses(), subject=st.sampled_from(["M50", "F50", "F85"]),
       seat=st.sampled_from(["rigid", "rigid", "cushion", "stroking", "suspension"]))
def test_a_pulse_within_the_bounds_is_answered_or_refused_clearly(pulse, subject, seat):
    try:
        r = run(pulse, subject=subject, seat=seat)
    except ModelRangeError as exc:
        assert str(exc).startswith("at t = ") and "beyond what the model describes" in str(exc)
        return
    assert np.all(np.isfinite(r.rec))
    assert np.max(np.abs(r.rec[:, OUT_COMPRESSION:OUT_COMPRESSION + 7])) <= C.JOINT_DEFORMATION_LIMIT
    j = json.loads(json_text(r.to_json()))
    assert "non_finite" not in j
    assert 0.0 <= j["risk"]["T12L1"] <= 1.0 and np.isfinite(j["DRIz"])
