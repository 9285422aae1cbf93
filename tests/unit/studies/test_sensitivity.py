"""The sensitivity study's machinery against scipy and known answers: Latin hypercube sampling,
Pearson correlations with Fisher-z intervals, the linear metamodel, a planted dependence."""
import math

import numpy as np
import pandas as pd
import pytest

from lumbar_fmu.model.study_parameters import model_parameters
from lumbar_fmu.parameters.study_variables import study_variables
from lumbar_fmu.studies.batch import run_case
from lumbar_fmu.studies.sensitivity import analyse, lhs_samples, metamodel, pearson_ci, sensitivity_cases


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


