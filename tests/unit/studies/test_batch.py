"""The batch runner against the single-run API, and bad cases reported in their rows."""
import numpy as np
import pytest

from lumbar_fmu.errors import CaseError, InputError, ModelRangeError
from lumbar_fmu.experiments.seated import run
from lumbar_fmu.studies.batch import check_case, check_cases, run_case, run_cases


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


def test_an_unstable_step_is_refused_and_a_divergence_is_a_range_error():
    # 0.2 ms is past the seated model's stable limit (56 us): refused before it runs; forced through
    # (a study that vouches for its step, dt_checked), the state blows up and the row says so
    unstable = {"pulse": "halfsine:10g:50ms", "duration": 0.05, "dt": 2e-4}
    with pytest.raises(InputError, match="beyond this model's stable limit"):
        run_case(unstable)
    with pytest.raises(ModelRangeError, match="at t = .* s .*: the input is beyond what the model describes"):
        run_case({**unstable, "dt_checked": True})
    df = run_cases([unstable, {**unstable, "dt_checked": True}, {"pulse": "halfsine:10g:50ms", "duration": 0.05}])
    assert list(df["status"]) == [-1, -1, 0]
    assert df["error"][0].startswith("InputError: internal step 0.0002 s is beyond")
    assert df["error"][1].startswith("ModelRangeError: at t = ")
    assert df["T12L1.Fz_peak"][2] > 0


def test_bad_case_is_reported_not_lost():
    df = run_cases([{"pulse": "halfsine:10g:100ms", "duration": 0.05},
                    {"pulse": "nonsense"}, {"experiment": "flying"}])
    assert list(df["status"]) == [0, -1, -1]
    assert "unknown pulse" in df["error"][1] and "unknown experiment" in df["error"][2]




def test_a_seated_sample_with_its_own_body_holds_its_posture_with_its_own_state():
    from lumbar_fmu.experiments.activation import optimise
    from lumbar_fmu.model.study_parameters import model_parameters

    base = {"pulse": "halfsine:8g:60ms", "duration": 0.1}
    nominal = run_case(base)
    assert nominal["own_state"] is False  # the nominal body: the named relaxed state
    shifted = run_case({**base, "torsox": -0.03})
    assert shifted["status"] == 0 and shifted["own_state"] is True
    # the state is the study's optimisation for that body: the same case with those activations
    # given explicitly is the same run, and it differs from the nominal body's
    joints, muscles, body = model_parameters({"torsox": -0.03})
    r = optimise("M50", "relaxed", muscles, body=body, joints=joints)
    assert r.check.ok
    explicit = run_case({**base, "torsox": -0.03, "activation": [float(a) for a in r.activations]})
    assert explicit["T12L1.Fz_peak"] == shifted["T12L1.Fz_peak"]
    assert explicit["own_state"] is False
    assert abs(shifted["T12L1.Fz_peak"] / nominal["T12L1.Fz_peak"] - 1.0) > 1e-3
    # potted cases keep their named state (the study's sensitivity experiment)
    assert run_case({"experiment": "subfailure", "torsox": -0.03})["own_state"] is False


def test_a_repeated_input_is_checked_once_and_a_bad_one_is_still_refused():
    from lumbar_fmu.studies import batch

    batch._checked.clear()
    good = {"experiment": "seated", "pulse": "halfsine:{g}g:50ms", "g": 8, "duration": 0.05}
    check_cases([dict(good, case=k) for k in range(50)])
    assert len(batch._checked) == 1
    with pytest.raises(CaseError, match="duration"):
        check_case(dict(good, duration=-1.0))
    with pytest.raises(CaseError, match="duration"):
        check_case(dict(good, duration=-1.0))  # never remembered as runnable
    assert len(batch._checked) == 1
