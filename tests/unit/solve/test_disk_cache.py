"""Equilibria kept on disk (``solve/disk_cache.py``): a second process loads what the first solved,
bit for bit; a changed model, a damaged entry or a switched-off cache solves again."""
import dataclasses
import os
import subprocess
import sys

import numpy as np
import pytest

from lumbar_fmu.experiments.pulses import parse_pulse
from lumbar_fmu.model.occupant import Occupant
from lumbar_fmu.solve import disk_cache, simulation
from lumbar_fmu.solve.simulation import Simulation


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("LUMBAR_FMU_CACHE", str(tmp_path))
    monkeypatch.delenv(disk_cache.SWITCH, raising=False)
    disk_cache._folder.cache_clear()
    yield tmp_path
    disk_cache._folder.cache_clear()


def _entries(root):
    return sorted(p for p in (root / "results").rglob("*.pkl"))


def _no_solving(monkeypatch):
    def refuse(*a, **k):
        raise AssertionError("solved instead of loaded")
    monkeypatch.setattr(simulation, "static_equilibrium", refuse)


def _history(sim):
    p = parse_pulse("halfsine:10g:50ms")
    n = 800
    ain = np.zeros((n + 1, 2))
    ain[:, 0] = p.az(np.arange(n + 1) * sim.dt)
    sim.reset()
    assert sim.advance(ain) == 0
    return sim.track.copy()


def test_a_second_build_loads_the_first_ones_equilibrium(cache_dir, monkeypatch):
    model = Occupant("M50", "relaxed").model("seated")
    first = Simulation(model, disk=True)
    assert len(_entries(cache_dir)) == 1
    _no_solving(monkeypatch)
    second = Simulation(model, disk=True)
    assert np.array_equal(first.q_static, second.q_static) and first.dt == second.dt
    assert np.array_equal(first.static_out, second.static_out)
    assert np.array_equal(_history(first), _history(second))
    # a model changed in memory (2 % stiffer discs) is another entry: it is solved, not served
    jl = model.jl.copy()
    jl *= 1.02
    with pytest.raises(AssertionError, match="solved instead of loaded"):
        Simulation(dataclasses.replace(model, jl=jl), disk=True)
    # so is another step request
    with pytest.raises(AssertionError, match="solved instead of loaded"):
        Simulation(model, 2.5e-5, disk=True)


def test_a_damaged_entry_is_solved_again_and_rewritten(cache_dir):
    model = Occupant("F50", "relaxed").model("seated")
    ref = Simulation(model, disk=True)
    (entry,) = _entries(cache_dir)
    entry.write_bytes(b"not a pickle")
    again = Simulation(model, disk=True)
    assert np.array_equal(ref.q_static, again.q_static)
    assert disk_cache.load("simulation", ("nothing",)) is None
    (rewritten,) = _entries(cache_dir)
    assert rewritten.read_bytes() != b"not a pickle"


def test_switched_off_nothing_is_written(cache_dir, monkeypatch):
    monkeypatch.setenv(disk_cache.SWITCH, "0")
    Simulation(Occupant("M50", "relaxed").model("seated"), disk=True)
    assert _entries(cache_dir) == []


def test_other_source_states_beyond_the_newest_are_removed(cache_dir, monkeypatch):
    base = cache_dir / "results"
    for k in range(5):
        d = base / f"old{k}"
        d.mkdir(parents=True)
        os.utime(d, (1e9 + k, 1e9 + k))
    disk_cache.store("simulation", ("x",), 1.0)
    left = sorted(d.name for d in base.iterdir())
    assert left == sorted(["old2", "old3", "old4", disk_cache.source_state()])
    assert disk_cache.load("simulation", ("x",)) == 1.0 and disk_cache.load("simulation", ("y",)) is None


def test_a_new_process_finds_the_entry_of_the_last(cache_dir):
    code = ("from lumbar_fmu import run; r = run('halfsine:10g:50ms', duration=0.08); "
            "print(repr(r.t12l1_peak))")
    env = {**os.environ, "LUMBAR_FMU_CACHE": str(cache_dir)}
    a = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    (entry,) = _entries(cache_dir)
    stamp = entry.stat().st_mtime_ns
    b = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert a.stdout == b.stdout and float(a.stdout) > 1000.0
    assert _entries(cache_dir) == [entry] and entry.stat().st_mtime_ns == stamp  # read, not rewritten
