"""The native and the pythonfmu backends of every FMU give the same results in fmpy: they share the
variable table and the Numba kernels (the native one compiled ahead of time)."""
from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description

from lumbar_fmu.fmi.fmpy_run import simulate_pulse
from lumbar_fmu.fmi.variables import MODEL_IDENTIFIERS


@pytest.mark.parametrize("start", [{}, {"subject": 3, "activation": 2},
                                   {"activation": 0, "muscles": False, "iap": False}])
def test_lumbar_spine_native_equals_pythonfmu(fmu_dir, pythonfmu_dir, start):
    res = {}
    for name, folder in (("native", fmu_dir), ("pythonfmu", pythonfmu_dir)):
        res[name] = simulate_pulse(folder / "LumbarSpine.fmu", "halfsine:10g:50ms", stop_time=0.12,
                                   output_interval=1e-3, start_values=dict(start))
    a, b = res["native"], res["pythonfmu"]
    assert a.dtype.names == b.dtype.names and len(a) == len(b) == 121
    for n in a.dtype.names[1:]:
        scale = max(float(np.max(np.abs(b[n]))), 1e-9)
        assert np.max(np.abs(a[n].astype(float) - b[n].astype(float))) <= 1e-9 * scale, n
    assert np.max(a["T12L1.Fz"]) > 1000.0


def test_variable_tables_are_the_same(fmu_dir, pythonfmu_dir):
    for model in ["LumbarSpine", *MODEL_IDENTIFIERS.values()]:
        a = read_model_description(str(fmu_dir / f"{model}.fmu"))
        b = read_model_description(str(pythonfmu_dir / f"{model}.fmu"))
        rows = [[(v.name, v.valueReference, v.causality, v.variability, v.type, v.unit, v.min, v.max,
                  _start(v)) for v in md.modelVariables] for md in (a, b)]
        assert rows[0] == rows[1], model


def _start(v) -> object:
    if v.causality == "output":
        return None
    return str(v.start).lower() if v.type == "Boolean" else float(v.start)


@pytest.mark.parametrize("kind", list(MODEL_IDENTIFIERS))
def test_seat_native_equals_pythonfmu(fmu_dir, pythonfmu_dir, kind):
    from fmpy import simulate_fmu

    t = np.arange(0.0, 0.1 + 5e-5, 1e-4)
    sig = np.zeros(len(t), dtype=[("time", float), ("floor.az", float), ("occupant.Fz", float)])
    sig["time"] = t
    sig["floor.az"] = np.where(t < 0.05, -150.0 * np.sin(np.pi * t / 0.05), 0.0)
    sig["occupant.Fz"] = 474.4 + np.where(t < 0.05, 2000.0 * np.sin(np.pi * t / 0.05), 0.0)
    res = [simulate_fmu(str(folder / f"{MODEL_IDENTIFIERS[kind]}.fmu"), stop_time=0.1, output_interval=1e-4,
                        input=sig) for folder in (fmu_dir, pythonfmu_dir)]
    for n in res[0].dtype.names[1:]:
        scale = max(float(np.max(np.abs(res[1][n].astype(float)))), 1e-9)
        assert np.max(np.abs(res[0][n].astype(float) - res[1][n].astype(float))) <= 1e-9 * scale, (kind, n)
