"""The Weibayes estimator on synthetic Weibull data, and the full-activation analysis (Cox,
chapter 6) against the study's incidence table."""
import math

import numpy as np
import pytest

from lumbar_fmu.experiments.weibayes import analysis, incidence, quantal_scale, weibayes, weibayes_grouped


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


#: the study's Weibayes scales (N), Cox, Table 15 (chapter 6, risk_weibull.csv)
STUDY_SCALES = {"male_1945": 6340.0, "male_2010": 5873.0, "female_1945": 5851.0, "female_2010": 6127.0}


def test_weibayes_analysis_against_the_study_table():
    inc = incidence()
    assert (inc["male"]["fractured"], inc["male"]["n"]) == (359, 1058)  # the study's raw incidence
    assert inc["female"]["fractured"] == 230 and abs(inc["female"]["n"] - 1204) <= 1
    assert inc["all"]["lumbar_fractures"] == 14  # 10 + 4
    j = analysis()
    for name in ("male_1945", "male_2010", "female_1945", "female_2010"):
        c = j["curves"][name]
        assert c["shape"] == 3.199 and c["ci95_N"][0] < c["scale_N"] < c["ci95_N"][1]
        assert c["study_scale_N"] == STUDY_SCALES[name]  # risk_weibull.csv (Cox, Table 15)
    # a population whose muscles were weaker (1939 PCSA) broke at a lower force
    assert j["curves"]["male_1945"]["scale_N"] < j["curves"]["male_2010"]["scale_N"]


def test_tetanus_strength_adds_up_and_explains_the_gap():
    from lumbar_fmu.experiments.weibayes import tetanic_force, tetanus_strength
    from lumbar_fmu.model.muscles import group_table
    from lumbar_fmu.parameters import constants as C

    st = tetanus_strength("M50")
    rows = group_table()
    for g, v in st["groups"].items():
        # F0 = PCSA (both sides) x sigma_max, the PCSA its table's, the tension at most F0 plus fibre damping
        assert v["pcsa_cm2_per_side"] == pytest.approx(float(rows[g]["pcsa_cm2"]), rel=1e-9)
        assert v["F0_N"] == pytest.approx(2 * float(rows[g]["pcsa_cm2"]) * 1e-4 * C.SIGMA_MAX, rel=1e-9)
        assert 0.0 < v["tetanus_N"] <= 1.05 * v["F0_N"]  # F0, plus the passive force of a stretched fibre
        assert v["source"] == rows[g]["pcsa_source"]
    p = st["T12L1_paths_N"]
    # supine, no gravity, at rest: the paths across T12/L1 cancel, the joint carries the strands'
    # pull less what the IAP and the tissue take
    assert sum(p.values()) == pytest.approx(0.0, abs=1e-6)
    assert p["joint"] == pytest.approx(tetanic_force("M50"), rel=1e-12)
    assert p["muscles"] < -p["joint"] < 0.0 and p["iap"] > 0.0
    j = analysis()
    c = j["curves"]["male_2010"]
    implied = c["tetanic_T12L1_N"] * STUDY_SCALES["male_2010"] / c["scale_N"]
    assert c["implied_tetanic_T12L1_N"] == pytest.approx(implied)
    assert c["pcsa_factor_needed"] > j["pcsa_sf_range"][1]  # outside the study's PCSA range: not applied


def test_each_sample_can_have_its_own_optimised_state():
    # a posterior torso offset: the optimisation on that body holds the standing torso within 3 mm
    from lumbar_fmu.experiments.activation import optimise
    from lumbar_fmu.model.parameter_sets import BodyParameters
    from lumbar_fmu.parameters import constants as C

    r = optimise("M50", "relaxed", body=BodyParameters(torso_dx=-0.04))
    assert r.check.ok and abs(r.check.torso_dx) <= C.TORSO_AP_LIMIT * 1.0001
    default = optimise("M50", "relaxed")
    # the offset torso needs its flexors (rectus abdominis, obliques), the reference one does not
    assert r.activations[2] > 10 * default.activations[2]
