"""The Weibayes estimator on synthetic Weibull data, and the full-activation analysis (brief section
11) against the study's incidence table."""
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


#: the study's Weibayes scales (N), seed Table 15 (brief section 11, risk_weibull.csv)
SEED_SCALES = {"male_1945": 6340.0, "male_2010": 5873.0, "female_1945": 5851.0, "female_2010": 6127.0}


def test_weibayes_analysis_against_the_study_table():
    inc = incidence()
    assert (inc["male"]["fractured"], inc["male"]["n"]) == (359, 1058)  # the brief's raw incidence
    assert inc["female"]["fractured"] == 230 and abs(inc["female"]["n"] - 1204) <= 1
    assert inc["all"]["lumbar_fractures"] == 14  # 10 + 4
    j = analysis()
    for name in ("male_1945", "male_2010", "female_1945", "female_2010"):
        c = j["curves"][name]
        assert c["shape"] == 3.199 and c["ci95_N"][0] < c["scale_N"] < c["ci95_N"][1]
        assert c["seed_scale_N"] == SEED_SCALES[name]  # risk_weibull.csv (seed Table 15)
    # a population whose muscles were weaker (1939 PCSA) broke at a lower force
    assert j["curves"]["male_1945"]["scale_N"] < j["curves"]["male_2010"]["scale_N"]
