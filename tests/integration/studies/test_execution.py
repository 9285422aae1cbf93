"""Studies at scale: Latin hypercube sampling, correlations and metamodels against scipy and known
answers, the batch runner against the single-run API, Dask against serial, interrupted sweeps,
and the Weibayes estimator on synthetic Weibull data."""
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from lumbar_fmu.experiments.seated import run
from lumbar_fmu.experiments.weibayes import analysis, incidence, quantal_scale, weibayes, weibayes_grouped
from lumbar_fmu.model.study_parameters import model_parameters, study_variables
from lumbar_fmu.studies.batch import run_case, run_cases
from lumbar_fmu.studies.execution import StudyError, execute
from lumbar_fmu.studies.sensitivity import analyse, lhs_samples, metamodel, pearson_ci, sensitivity_cases
from lumbar_fmu.studies.sweep import SpecError, read_spec, sweep_cases

REPO = Path(__file__).resolve().parents[1]


# -- sampling ------------------------------------------------------------------------------------
def test_lhs_samples_lie_in_the_ranges_and_are_stratified():
    variables = study_variables()
    assert len(variables) == 28
    n = 44
    x = lhs_samples(n, seed=7)
    lo = np.array([v.low for v in variables])
    hi = np.array([v.high for v in variables])
    assert x.shape == (n, 28)
    assert np.all(x >= lo) and np.all(x <= hi)
    strata = np.floor((x - lo) / (hi - lo) * n).astype(int)
    for k in range(28):  # each of the n equal strata of each variable holds exactly one case
        assert sorted(strata[:, k]) == list(range(n)), variables[k].name
    assert np.array_equal(x, lhs_samples(n, seed=7)), "a seed gives the same cases"
    assert not np.array_equal(x, lhs_samples(n, seed=8))


def test_nominal_variables_are_the_default_model():
    nominal = {v.name: v.nominal for v in study_variables()}
    assert model_parameters(nominal) == model_parameters({})
    a = run_case({"experiment": "subfailure", **nominal})
    b = run_case({"experiment": "subfailure"})
    assert a == b
    with pytest.raises(ValueError, match="unknown study variable"):
        model_parameters({"StiffSF": 1.0})


# -- statistics ----------------------------------------------------------------------------------
def test_pearson_and_confidence_interval_agree_with_scipy():
    from scipy.stats import pearsonr

    rng = np.random.default_rng(3)
    rho = 0.6
    cov = [[1.0, rho], [rho, 1.0]]
    for n in (44, 500):
        xy = rng.multivariate_normal([0, 0], cov, size=n)
        r, lo, hi = pearson_ci(xy[:, 0], xy[:, 1])
        ref = pearsonr(xy[:, 0], xy[:, 1])
        ci = ref.confidence_interval(0.95)
        assert r == pytest.approx(ref.statistic, abs=1e-12)
        assert (lo, hi) == pytest.approx((ci.low, ci.high), abs=1e-9)
        assert lo < rho < hi
    assert all(math.isnan(v) for v in pearson_ci(np.ones(10), np.arange(10.0)))


def test_metamodel_recovers_a_linear_response():
    rng = np.random.default_rng(5)
    lo, hi = np.array([0.0, 10.0, -1.0]), np.array([2.0, 30.0, 1.0])
    x = lo + (hi - lo) * rng.random((60, 3))
    y = 4.0 + 3.0 * x[:, 0] - 0.5 * x[:, 1] + 0.0 * x[:, 2]
    m = metamodel(x, y, ["a", "b", "c"], lo, hi)
    assert m["coef_per_unit"]["a"] == pytest.approx(3.0, abs=1e-9)
    assert m["coef_per_unit"]["b"] == pytest.approx(-0.5, abs=1e-9)
    assert m["coef_per_unit"]["c"] == pytest.approx(0.0, abs=1e-9)
    assert m["coef_half_range"]["b"] == pytest.approx(-0.5 * 10.0, abs=1e-9)
    assert m["r2"] == pytest.approx(1.0, abs=1e-12)


def test_sensitivity_analysis_finds_a_planted_dependence():
    # the analysis on a table where one response follows one variable: it must rank it first
    cases = sensitivity_cases(44, seed=2)
    table = pd.DataFrame(cases)
    table["status"] = 0
    table["T12L1.Fz_peak"] = 1000.0 + 800.0 * table["ComSF"] + 10.0 * np.sin(np.arange(44))
    res = analyse(table, responses=["T12L1.Fz_peak"])
    r = res.correlations["ComSF"]["T12L1.Fz_peak"]
    assert r["r"] > 0.99 and r["ci"][0] > 0.95
    assert res.metamodels["T12L1.Fz_peak"]["coef_per_unit"]["ComSF"] == pytest.approx(800.0, rel=0.01)


# -- the batch runner ------------------------------------------------------------------------------
def test_batch_case_equals_the_single_run_api():
    case = {"pulse": "halfsine:{g}g:100ms", "g": 12, "subject": "F50", "seat": "stroking",
            "seat.limit_load_g": 12.0, "duration": 0.2}
    b = run_case(case)
    r = run("halfsine:12g:100ms", subject="F50", seat="stroking", seat_params={"limit_load_g": 12.0},
            duration=0.2)
    # the same equations and step: equal up to floating-point rounding (the batch's shared input
    # array is read-only, for which Numba compiles its own specialisation)
    pairs = {"DRIz": (b["DRIz"], r.driz), "risk": (b["risk_T12L1"], r.risk_t12l1),
             "stroke": (b["seat_stroke_m"], r.to_json()["seat"]["stroke_used_m"]),
             "T12L1.Fz_min": (b["T12L1.Fz_min"], float(np.min(r.joint("T12L1", "Fz"))))}
    for j in ("T12L1", "L5S1"):
        pairs.update({f"{j}.{k}": (b[f"{j}.{k}_peak"], r.peak[j][k]) for k in ("Fz", "Fx", "My")})
        pairs[f"{j}.t_Fz"] = (b[f"{j}.t_Fz"], r.peak[j]["t_Fz"])
    bad = {k: (x, y, (x - y) / y) for k, (x, y) in pairs.items() if abs(x - y) > 1e-10 * abs(y)}
    assert not bad, bad
    # a cached simulation reused for the same model gives the same answer bit for bit
    assert run_case(case) == b


def test_bad_case_is_reported_not_lost():
    df = run_cases([{"pulse": "halfsine:10g:100ms", "duration": 0.05},
                    {"pulse": "nonsense"}, {"experiment": "flying"}])
    assert list(df["status"]) == [0, -1, -1]
    assert "unknown pulse" in df["error"][1] and "unknown experiment" in df["error"][2]


# -- Dask and Parquet ----------------------------------------------------------------------------
def _cases():
    return [{"pulse": "halfsine:{g}g:80ms", "g": g, "subject": s, "seat": seat, "duration": 0.12}
            for g in (6, 12) for s in ("M50", "F85") for seat in ("rigid", "suspension")]


def test_dask_and_serial_give_identical_results(tmp_path):
    serial, _info_s = execute(_cases(), tmp_path / "serial", scheduler="serial", progress=False, chunk=3)
    dask, info_d = execute(_cases(), tmp_path / "dask", scheduler=None, workers=2, progress=False, chunk=3)
    assert info_d["workers"] == 2
    pd.testing.assert_frame_equal(serial, dask)
    on_disk = pd.read_parquet(tmp_path / "dask" / "results.parquet")
    pd.testing.assert_frame_equal(on_disk, dask)
    assert len(serial) == 8 and list(serial["case"]) == list(range(8))


def test_restart_skips_finished_cases_and_refuses_another_study(tmp_path):
    df, _info = execute(_cases(), tmp_path, scheduler="serial", progress=False, chunk=3)
    again, info2 = execute(_cases(), tmp_path, scheduler="serial", progress=False, chunk=3)
    assert info2["cases_run"] == 0 and info2["cases_resumed"] == 8
    pd.testing.assert_frame_equal(df, again)
    other = _cases()
    other[0]["g"] = 7
    with pytest.raises(StudyError, match="holds the results of another study"):
        execute(other, tmp_path, scheduler="serial", progress=False, chunk=3)


SPEC = """
name = "test sweep"
subjects = ["M50", "F50"]
activations = ["relaxed"]
pulse = "halfsine:{g}g:80ms"
g = [4, 8, 12, 16, 20]
seats = ["rigid", "stroking"]
duration = 0.12

[seat_params.stroking]
limit_load_g = [10.0, 14.5]
"""


def test_sweep_spec_grid(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(SPEC)
    cases = sweep_cases(read_spec(f))
    # per subject: 5 rigid + 5 x 2 stroking
    assert len(cases) == 2 * (5 + 10)
    assert {c["seat"] for c in cases} == {"rigid", "stroking"}
    assert sorted({c.get("seat.limit_load_g") for c in cases if c["seat"] == "stroking"}) == [10.0, 14.5]
    bad = tmp_path / "bad.toml"
    bad.write_text(SPEC.replace("limit_load_g = [10.0, 14.5]", "limit_load_g = [99.0]"))
    with pytest.raises(ValueError, match="outside the accepted range 2-40"):
        sweep_cases(read_spec(bad))
    bad.write_text("subjects = ['M50'\n")
    with pytest.raises(SpecError, match="bad.toml"):
        read_spec(bad)


def test_interrupted_sweep_restarted_loses_and_duplicates_nothing(tmp_path, cli_env):
    spec = tmp_path / "s.toml"
    spec.write_text(SPEC)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "lumbar_fmu.cli", "sweep", str(spec), "--out", str(out), "--serial",
           "--chunk", "2", "--no-plots"]
    proc = subprocess.Popen(cmd, env=cli_env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)
    parts = out / "parts"
    deadline = time.time() + 120
    while time.time() < deadline and len(list(parts.glob("part-*.parquet"))) < 3:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)  # the hard way: no clean-up runs
    proc.wait()
    done_before = len(list(parts.glob("part-*.parquet")))
    assert 3 <= done_before < 15, "the sweep was killed part-way"
    assert not (out / "results.parquet").exists()
    p = subprocess.run(cmd + ["--json"], env=cli_env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    info = json.loads(p.stdout)["run"]
    assert info["cases_resumed"] == 2 * done_before and info["cases_run"] == 30 - 2 * done_before
    df = pd.read_parquet(out / "results.parquet")
    assert len(df) == 30 and sorted(df["case"]) == list(range(30))
    fresh, _ = execute(sweep_cases(read_spec(spec)), tmp_path / "fresh", scheduler="serial",
                       progress=False, chunk=2)
    pd.testing.assert_frame_equal(df, fresh)


def test_cli_sensitivity_json(tmp_path, cli_env):
    p = subprocess.run([sys.executable, "-m", "lumbar_fmu.cli", "sensitivity", "--cases", "12", "--seed", "3",
                        "--out", str(tmp_path), "--serial", "--json"], env=cli_env, capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    j = json.loads(p.stdout)
    assert len(j["correlations"]) == 28
    c = j["correlations"]["ComSF"]["T12L1.Fz_peak"]
    assert -1 <= c["ci"][0] <= c["r"] <= c["ci"][1] <= 1
    assert {"T12L1", "L5S1", "IAP"} <= set(j["findings"])
    assert (tmp_path / "tornado" / "T12L1.Fz_peak.png").stat().st_size > 5000
    assert len(pd.read_parquet(tmp_path / "results.parquet")) == 12


# -- Weibayes --------------------------------------------------------------------------------------
def test_weibayes_recovers_the_scale_of_synthetic_data():
    rng = np.random.default_rng(11)
    shape, scale = 3.2, 5000.0
    n = 4000
    life = scale * rng.weibull(shape, n)
    censor = rng.uniform(2000.0, 9000.0, n)  # random right-censoring: suspensions
    failures = life[life <= censor]
    suspensions = censor[life > censor]
    eta, lo, hi = weibayes(failures, suspensions, shape)
    r = failures.size
    se = scale / (shape * math.sqrt(r))  # asymptotic standard error of the scale at known shape
    assert abs(eta - scale) < 3.0 * se
    assert lo < scale < hi
    # grouped data (everyone at one load): closed form, and the binomial MLE beside it
    assert weibayes_grouped(4000.0, 1000, 250, shape)[0] == pytest.approx(4000.0 * 4.0 ** (1 / shape))
    p = 1.0 - math.exp(-(4000.0 / quantal_scale(4000.0, 1000, 250, shape)) ** shape)
    assert p == pytest.approx(0.25, rel=1e-12)
    with pytest.raises(ValueError, match="at least one failure"):
        weibayes([], [100.0], shape)


def test_weibayes_analysis_against_the_study_table():
    inc = incidence()
    assert (inc["male"]["fractured"], inc["male"]["n"]) == (359, 1058)  # the brief's raw incidence
    assert inc["female"]["fractured"] == 230 and abs(inc["female"]["n"] - 1204) <= 1
    assert inc["all"]["lumbar_fractures"] == 14  # 10 + 4
    j = analysis()
    for name in ("male_1945", "male_2010", "female_1945", "female_2010"):
        c = j["curves"][name]
        assert c["shape"] == 3.199 and c["ci95_N"][0] < c["scale_N"] < c["ci95_N"][1]
        assert c["difference_pct"] == pytest.approx(100 * (c["scale_N"] / c["seed_scale_N"] - 1))
    # a population whose muscles were weaker (1939 PCSA) broke at a lower force
    assert j["curves"]["male_1945"]["scale_N"] < j["curves"]["male_2010"]["scale_N"]
