"""``lumbar-fmu validate``: the model against the study, on the reduced set CI runs (--quick: all
but the 44-case sensitivity study), as a user calls it."""
from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from lumbar_fmu.parameters import constants as C
from lumbar_fmu.studies.validation import CASES, QUICK, select, validate

KEYS = {"name", "model", "reference", "unit", "tolerance", "pass", "source"}


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("validate")
    env = {**os.environ, "MPLBACKEND": "Agg"}
    p = subprocess.run([sys.executable, "-m", "lumbar_fmu.cli", "validate", "--quick", "--json", "--out", str(out)],
                       capture_output=True, text=True, env=env, timeout=300)
    return p, out


def test_json_lists_every_quick_case_and_exits_0_with_misses(quick):
    p, _ = quick
    assert p.returncode == 0, p.stderr
    rows = json.loads(p.stdout)["cases"]
    assert [r["name"] for r in rows] == list(QUICK)
    for r in rows:
        assert KEYS <= set(r)
        err = abs(r["model"] - r["reference"]) if not r["relative"] else abs(r["model"] / r["reference"] - 1.0)
        assert r["pass"] == (err <= r["tolerance"]), r
    by = {r["name"]: r for r in rows}
    # the calibration holds; the DRIz oscillator meets its closed form
    for name in ("sub-failure T12/L1 peak (D = 3 mm)", "failure T12/L1 peak", "failure strain energy at the peak"):
        assert by[name]["pass"], by[name]
    assert by["DRIz of a 10 g step against its closed form"]["pass"]
    assert by["DRIz of a 10 g step against its closed form"]["reference"] == pytest.approx(14.86, abs=0.01)
    # misses are reported, not hidden: exit 0 and pass false
    assert not all(r["pass"] for r in rows)
    assert by["whole model sub-failure T12/L1 peak, M50 tensed"]["reference"] == C.STUDY_SUBFAILURE_TENSED


def test_the_report_has_the_matrix_and_its_figures(quick):
    _, out = quick
    text = (out / "validation.md").read_text()
    assert text.startswith("# lumbar-fmu validation report")
    for name in QUICK:
        assert f"| {name} |" in text
    for fig in ("potted.png", "potted_bare.png", "potted_full.png", "weibayes.png", "driz.png",
                "load_paths_relaxed.png", "load_paths_tensed.png"):
        assert (out / fig).stat().st_size > 10_000, fig
        assert f"]({fig})" in text
    assert json.loads((out / "validation.json").read_text())["cases"][0]["name"] == QUICK[0]


def test_the_api_selects_cases_and_reuses_runs():
    cases = select(["failure T12/L1 peak", "failure T12/L1 risk"])
    assert [c.name for c in cases] == ["failure T12/L1 peak", "failure T12/L1 risk"]
    rows = validate(cases)
    assert rows[0]["model"] == pytest.approx(C.TARGET_FAILURE_PEAK, rel=0.02)
    assert len(CASES) > len(QUICK) and set(QUICK) < {c.name for c in CASES}


def test_without_the_studies_extra_the_full_report_says_so_before_running(monkeypatch):
    from lumbar_fmu.errors import MissingExtraError
    from lumbar_fmu.studies import validation

    def missing(module, extra):
        raise MissingExtraError(f"this needs {module}, from the '{extra}' extra")

    ran = []
    monkeypatch.setattr(validation, "require", missing)
    monkeypatch.setitem(validation.RUNS, "subfailure", lambda p: ran.append(1))
    with pytest.raises(MissingExtraError, match="validate --quick, which leaves it out"):
        validation.run_validation(None, quick=False, progress=False)
    assert ran == []  # nothing ran before the refusal
