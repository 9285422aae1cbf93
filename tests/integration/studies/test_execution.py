"""Studies at scale: Dask (a LocalCluster and a scheduler by its tcp:// address) against serial,
incremental Parquet with restarts, an interrupted sweep, and the sensitivity command line."""
import json
import math
import subprocess
import sys
import textwrap

import pandas as pd
import pytest

from lumbar_fmu.studies.execution import StudyError, execute
from lumbar_fmu.studies.sweep import SpecError, read_spec, sweep_cases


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


def test_a_running_scheduler_by_its_address(tmp_path):
    # the --scheduler tcp://host:port path: a cluster started apart from the study, workers in
    # their own processes
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=40) as cluster:
        assert cluster.scheduler_address.startswith("tcp://")
        remote, info = execute(_cases(), tmp_path / "remote", scheduler=cluster.scheduler_address,
                               progress=False, chunk=3)
    assert info["workers"] == 2
    serial, _ = execute(_cases(), tmp_path / "serial", scheduler="serial", progress=False, chunk=3)
    pd.testing.assert_frame_equal(serial, remote)


def test_an_unreachable_scheduler_is_a_clear_error(tmp_path):
    with pytest.raises(StudyError, match=r"cannot reach the Dask scheduler at tcp://127.0.0.1:9"):
        execute(_cases(), tmp_path, scheduler="tcp://127.0.0.1:9", progress=False, chunk=3,
                connect_timeout=2.0)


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


#: a sweep that kills its own process (SIGKILL: no clean-up runs) right after its third part file
KILLED_SWEEP = textwrap.dedent("""
    import os, signal, sys
    import lumbar_fmu.studies.execution as ex
    write, parts = ex._write_part, []
    def write_then_die(df, path):
        write(df, path)
        parts.append(path)
        if len(parts) == 3:
            os.kill(os.getpid(), signal.SIGKILL)
    ex._write_part = write_then_die
    from lumbar_fmu.cli import main
    sys.exit(main(sys.argv[1:]))
""")


def test_interrupted_sweep_restarted_loses_and_duplicates_nothing(tmp_path, cli_env):
    spec = tmp_path / "s.toml"
    spec.write_text(SPEC)
    out = tmp_path / "out"
    args = ["sweep", str(spec), "--out", str(out), "--serial", "--chunk", "2", "--no-plots"]
    killed = subprocess.run([sys.executable, "-c", KILLED_SWEEP, *args], env=cli_env, capture_output=True,
                            text=True, timeout=300)
    assert killed.returncode == -9, killed.stderr[-2000:]
    parts = sorted(p.name for p in (out / "parts").glob("part-*.parquet"))
    assert parts == ["part-00000.parquet", "part-00001.parquet", "part-00002.parquet"]
    assert not (out / "results.parquet").exists()
    p = subprocess.run([sys.executable, "-m", "lumbar_fmu.cli", *args, "--json"], env=cli_env,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    info = json.loads(p.stdout)["run"]
    assert info["cases_resumed"] == 6 and info["cases_run"] == 24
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
    table = pd.read_parquet(tmp_path / "results.parquet")
    assert len(table) == 12
    # the reported r and its interval, recomputed from the written table by scipy and by the
    # closed form of Fisher's z (atanh r +- 1.96 / sqrt(n - 3))
    from scipy.stats import pearsonr

    for var, resp in (("ComSF", "T12L1.Fz_peak"), ("ShearSF", "L5S1.Fz_peak"), ("IAPinit", "iap_peak")):
        c = j["correlations"][var][resp]
        r = pearsonr(table[var], table[resp]).statistic
        assert c["r"] == pytest.approx(r, abs=1e-12)
        half = 1.959963984540054 / math.sqrt(len(table) - 3)
        assert c["ci"] == pytest.approx([math.tanh(math.atanh(r) - half), math.tanh(math.atanh(r) + half)], abs=1e-9)
    assert {"T12L1", "L5S1", "IAP"} <= set(j["findings"])
    assert (tmp_path / "tornado" / "T12L1.Fz_peak.png").stat().st_size > 5000


