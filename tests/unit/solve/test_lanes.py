"""Cases side by side (``solve.lanes``) against the single-case integrator, case by case.

The lane kernels do the same arithmetic per case as ``kernels.integrator.advance`` (no fast-math
reassociation or contraction that could differ between the vector and the scalar code), so each
case must come out as its own run: to 1e-12 relative here (in practice bit for bit).
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from lumbar_fmu.kernels.layout import IQ, NQ, OUT_SEAT_FZ, SEAT_P
from lumbar_fmu.kernels.lane_layout import LANES
from lumbar_fmu.solve.lanes import advance_many, structure
from lumbar_fmu.solve.simulation import Simulation
from lumbar_fmu.studies.batch import _prepare, run_case, run_cases

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "golden"))
from cases import CASES

RTOL = 1e-12


def _single(sim: Simulation, ain: np.ndarray) -> tuple[int, object]:
    sim.reset()
    status = sim.advance(ain)
    return status, sim.state.copy()


def _assert_same(single: tuple, lane: tuple, what: str) -> None:
    (s0, a), (s1, b) = single, lane
    assert s0 == s1, f"{what}: status {s0} alone, {s1} side by side"
    assert a.t == pytest.approx(b.t, rel=1e-15, abs=0.0), what
    for name in ("y", "track", "acc", "out"):
        x, z = getattr(a, name), getattr(b, name)
        fin = np.isfinite(x)
        assert np.array_equal(fin, np.isfinite(z)), f"{what}: {name} finite in one run only"
        scale = np.maximum(np.abs(x[fin]), np.abs(z[fin]))
        err = np.abs(x[fin] - z[fin])
        bad = err > RTOL * scale
        assert not bad.any(), f"{what}: {name}[{np.flatnonzero(fin)[bad][:5]}] differs by {err[bad].max():.3g}"


def _captured(kind: str, args: dict, monkeypatch) -> tuple[Simulation, np.ndarray]:
    """The simulation and input table the API runs a golden case with."""
    seen = []
    advance = Simulation.advance

    def spy(self, ain, *a, **k):
        seen.append((self, np.array(ain)))
        return advance(self, ain, *a, **k)

    monkeypatch.setattr(Simulation, "advance", spy)
    if kind == "potted":
        from lumbar_fmu import sacral_displacement
        sacral_displacement(**args)
    else:
        from lumbar_fmu import run
        run(**args)
    monkeypatch.undo()
    assert len(seen) == 1
    return seen[0]


GOLDEN = [n for n, (kind, _) in CASES.items() if kind in ("run", "run-posture", "potted")]


@pytest.mark.parametrize("name", GOLDEN)
def test_each_golden_case_as_one_member_of_a_batch_equals_its_own_run(name, monkeypatch):
    kind, args = CASES[name]
    sim, ain = _captured(kind, args, monkeypatch)
    # the golden case among others of its structure: the same model on weaker and stronger inputs
    ains = [ain * 0.5, ain, ain * 1.25, ain[: len(ain) // 2 + 1] * 0.8]
    single = [_single(sim, a) for a in ains]
    lane = advance_many([sim] * len(ains), ains)
    for k, (s, r) in enumerate(zip(single, lane)):
        _assert_same(s, r, f"{name} member {k}")
    assert single[1][0] == 0


def _sims_and_inputs(cases: list[dict]) -> tuple[list, list]:
    ready = [_prepare(c) for c in cases]
    return [r[1] for r in ready], [r[2] for r in ready]


def test_a_batch_whose_cases_leave_the_range_lift_off_and_stroke_the_seat():
    base = {"seat": "stroking", "seat.limit_load_g": 10.0, "duration": 0.25}
    cases = [{**base, "pulse": "halfsine:4g:100ms"},            # elastic: the absorber does not stroke
             {**base, "pulse": "halfsine:18g:80ms"},            # strokes
             {**base, "pulse": "halfsine:300g:40ms"},           # leaves the valid range
             {**base, "pulse": "halfsine:-1.6g:60ms"},          # the floor drops: lift-off, landing
             {**base, "pulse": "halfsine:2.5g:40ms", "pulse_scale": -1.0},  # the same, reversed
             {**base, "pulse": "halfsine:9g:100ms"}]
    sims, ains = _sims_and_inputs(cases)
    assert len({structure(s) for s in sims}) == 1
    lane = advance_many(sims, ains)
    single = [_single(s, a) for s, a in zip(sims, ains)]
    for k, (s, r) in enumerate(zip(single, lane)):
        _assert_same(s, r, cases[k]["pulse"])
    status = [r[0] for r in lane]
    assert status[2] > 0 and status.count(0) == 5, status
    assert lane[1][1].y[SEAT_P] > 0.1 and lane[5][1].y[SEAT_P] > 0.0  # the absorber stroked
    assert lane[0][1].y[SEAT_P] == 0.0
    # lift-off and landing: the contact force fell to zero during the run, then carried again
    for k in (3, 4):
        sim, ain = sims[k], ains[k]
        sim.reset()
        rec = np.zeros((len(ain) - 1, sim.state.out.size))
        assert sim.advance(ain, rec=rec) == 0
        fz = rec[:, OUT_SEAT_FZ]
        first_off = np.flatnonzero(fz == 0.0)
        assert first_off.size and (fz[first_off[0]:] > 0.0).any(), cases[k]["pulse"]


@pytest.mark.parametrize("b", [1, 3, 17])
def test_batches_of_1_3_and_17_cases(b):
    assert b % 4 and b != LANES  # not a multiple of the vector width, nor a full block
    cases = [{"pulse": f"halfsine:{6 + k % 9}g:{60 + 5 * k}ms", "duration": 0.12} for k in range(b)]
    sims, ains = _sims_and_inputs(cases)
    lane = advance_many(sims, ains)
    assert len(lane) == b
    for k, (s, a) in enumerate(zip(sims, ains)):
        _assert_same(_single(s, a), lane[k], cases[k]["pulse"])
    peaks = [r[1].track[0] for r in lane]
    assert len(set(peaks)) == b  # each lane ran its own case


def test_sampled_parameters_per_case_side_by_side():
    from lumbar_fmu.studies.sensitivity import sensitivity_cases

    cases = sensitivity_cases(LANES + 2, seed=3, duration=0.02)
    sims, ains = _sims_and_inputs(cases)
    assert len({id(s) for s in sims}) == len(cases)  # a model of its own per case
    lane = advance_many(sims, ains)
    for k, (s, a) in enumerate(zip(sims, ains)):
        _assert_same(_single(s, a), lane[k], f"sample {k}")
    assert np.ptp([r[1].y[IQ:IQ + NQ].sum() for r in lane]) > 0.0


def test_run_cases_gives_the_table_of_the_cases_one_by_one():
    cases = [{"pulse": "halfsine:{g}g:80ms", "g": g, "duration": 0.15, "case": k}
             for k, g in enumerate(np.linspace(5.0, 14.0, LANES + 3))]
    cases.append({"pulse": "halfsine:10g:50ms", "subject": "F50", "duration": 0.1, "case": 99})
    cases.append({"pulse": "nonsense", "case": 100})
    df = run_cases(cases)
    assert list(df["status"])[-1] == -1 and "unknown pulse" in df["error"].iloc[-1]
    for k, c in enumerate(cases[:-1]):
        one = run_case(c)
        row = df.iloc[k]
        for key, v in one.items():
            if isinstance(v, float) and np.isfinite(v):
                assert row[key] == pytest.approx(v, rel=RTOL, abs=1e-300), (k, key)
            else:
                assert row[key] == v or (isinstance(v, float) and np.isnan(row[key])), (k, key)
