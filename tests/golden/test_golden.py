"""Golden results: every pinned output of the golden cases (``results.json``) reproduces to 1e-6
relative. Times of peaks are quantised to the internal step and compare to within 1.5 steps."""
from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from cases import CASES, compute

RESULTS = json.loads((Path(__file__).parent / "results.json").read_text())["cases"]
RTOL = 1e-6


def compare(name: str, got: dict, want: dict) -> list[str]:
    """The keys of case ``name`` whose values moved beyond the tolerance, with both values."""
    bad = []
    if set(got) != set(want):
        bad.append(f"keys differ: new {sorted(set(got) - set(want))}, lost {sorted(set(want) - set(got))}")
    dt = want.get("dt", 5e-5)
    for k in sorted(set(got) & set(want)):
        a, b = got[k], want[k]
        if k.split(".")[-1].startswith("t_"):
            ok = abs(a - b) <= 1.5 * dt
        else:
            ok = (math.isnan(a) and math.isnan(b)) or abs(a - b) <= RTOL * abs(b) + 1e-9
        if not ok:
            bad.append(f"{k}: {a!r} (golden {b!r}, {(a - b) / b if b else a - b:+.3g})")
    return bad


def test_every_case_is_pinned():
    assert set(RESULTS) == set(CASES)


@pytest.mark.parametrize("name", [n for n, (kind, _) in CASES.items() if kind != "fmu"])
def test_golden(name):
    bad = compare(name, compute(name), RESULTS[name]["values"])
    assert not bad, f"{name}: " + "; ".join(bad[:12])


@pytest.mark.parametrize("name", [n for n, (kind, _) in CASES.items() if kind == "fmu"])
def test_golden_fmu(name, lumbar_fmu_path):
    bad = compare(name, compute(name, lumbar_fmu_path), RESULTS[name]["values"])
    assert not bad, f"{name}: " + "; ".join(bad[:12])
