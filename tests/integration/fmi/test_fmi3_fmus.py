"""The FMI 3.0 twins (``*_fmi3.fmu``, built by ``lumbar-fmu build`` from the same native core and
variable table as the FMI 2.0 FMUs): fmpy validates and runs them, they give the FMI 2.0 numbers,
and a plain C FMI 3.0 host runs them with an empty environment (the shared probes of FMI 2.0 and
3.0 error behaviour are in test_native_fmus.py)."""
from __future__ import annotations

import shutil
import subprocess
import zipfile
from xml.etree import ElementTree as ET

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from native_host import compile_host, run_host, unzip, wine

from lumbar_fmu.fmi.variables import (
    DISPLAY_UNITS, MODEL_IDENTIFIERS, lumbar_spine_arrays, lumbar_spine_variables, output_names, seat_variables,
)
from lumbar_fmu.parameters.anatomy import CONTRACT_JOINTS

G = 9.80665
NAMES = ["LumbarSpine"] + list(MODEL_IDENTIFIERS.values())


def _signal(name: str, t_end: float = 0.3, g: float = 10.0) -> np.ndarray:
    t = np.linspace(0.0, t_end, 3001)
    az = np.where(t < 0.05, g * G * np.sin(np.pi * t / 0.05), 0.0)
    return np.array(list(zip(t, az)), dtype=[("time", float), (name, float)])


@pytest.mark.parametrize("name", NAMES)
def test_fmi3_twin_validates_and_declares_its_capabilities(fmu_dir, name):
    from fmpy.validation import validate_fmu

    path = fmu_dir / f"{name}_fmi3.fmu"
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    assert md.fmiVersion == "3.0" and md.coSimulation.modelIdentifier == f"{name}_fmi3"
    with zipfile.ZipFile(path) as z:  # FMI 3.0's attribute names, as the file gives them
        cs = ET.fromstring(z.read("modelDescription.xml")).find("CoSimulation").attrib
    for flag in ("canGetAndSetFMUState", "canSerializeFMUState", "canHandleVariableCommunicationStepSize"):
        assert cs[flag] == "true", flag
    assert cs["hasEventMode"] == "false"
    # the same variables, value references and units as the FMI 2.0 FMU, plus time and the arrays
    md2 = read_model_description(str(fmu_dir / f"{name}.fmu"))
    v3 = {v.name: v for v in md.modelVariables}
    for v in md2.modelVariables:
        w = v3[v.name]
        assert (w.valueReference, w.causality, w.unit) == (v.valueReference, v.causality, v.unit), v.name
        assert w.type == {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}[v.type]
    assert v3["time"].causality == "independent"
    units = {u.name: u for u in md.unitDefinitions}
    for unit, shown in DISPLAY_UNITS.items():
        if unit in units:
            assert [d.name for d in units[unit].displayUnits] == [s[0] for s in shown]
            assert units[unit].displayUnits[0].factor == pytest.approx(shown[0][1], rel=1e-15)
    assert all(v.unit for v in md.modelVariables if v.type == "Float64")


def test_display_units_are_the_si_conversions():
    assert DISPLAY_UNITS["m/s2"][0] == ("g", pytest.approx(1 / 9.80665, rel=1e-15))
    # the conventional millimetre of mercury: 13595.1 kg/m3 x 9.80665 m/s2 x 1 mm (not the torr, 101325/760 Pa)
    assert dict(DISPLAY_UNITS["Pa"])["mmHg"] == pytest.approx(1 / (13595.1 * 9.80665e-3), rel=1e-12)
    assert dict(DISPLAY_UNITS["m"])["mm"] == 1000.0


@pytest.mark.parametrize("start", [{}, {"subject": 3, "activation": 2}, {"muscles": False, "activation": 0}])
def test_fmi3_lumbar_spine_gives_the_fmi2_history(fmu_dir, start):
    # fmpy runs both versions of the FMU; the same core computes the same T12/L1 history
    sig = _signal("seat.az")
    out = ["T12L1.Fz", "risk.T12L1", "DRIz", "iap.p"]
    runs = [simulate_fmu(str(fmu_dir / f), stop_time=0.3, output_interval=1e-3, input=sig, output=out,
                         start_values=start) for f in ("LumbarSpine.fmu", "LumbarSpine_fmi3.fmu")]
    a, b = runs
    assert len(a) == len(b) == 301
    for k in out:
        scale = max(float(np.max(np.abs(a[k]))), 1e-12)
        assert float(np.max(np.abs(a[k] - b[k]))) / scale < 1e-9, k
    assert np.max(a["T12L1.Fz"]) > 1500.0


@pytest.mark.parametrize("kind", list(MODEL_IDENTIFIERS))
def test_fmi3_seats_give_the_fmi2_history(fmu_dir, kind):
    name = MODEL_IDENTIFIERS[kind]
    sig = _signal("floor.az", 0.1)
    outs = output_names(seat_variables(kind), real_only=True)
    a, b = (simulate_fmu(str(fmu_dir / f), stop_time=0.1, output_interval=1e-4, input=sig, output=outs)
            for f in (f"{name}.fmu", f"{name}_fmi3.fmu"))
    for k in outs:
        scale = max(float(np.max(np.abs(a[k]))), 1e-12)
        assert float(np.max(np.abs(a[k] - b[k]))) / scale < 1e-9, (kind, k)
    assert np.min(a["seat.z"]) < 0.0 or kind == "rigid"


def test_joint_arrays_gather_the_scalar_outputs(fmu_dir, tmp_path):
    from fmpy import extract
    from fmpy.fmi3 import FMU3Slave

    path = fmu_dir / "LumbarSpine_fmi3.fmu"
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    arrays = lumbar_spine_arrays()
    assert [a[0] for a in arrays] == ["joints.Fz", "joints.Fx", "joints.My"]
    assert {v.name: v.dimensions[0].start for v in md.modelVariables if v.dimensions} == \
        {a[0]: len(CONTRACT_JOINTS) for a in arrays}
    fmu = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(path), str(tmp_path / "x")),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="arrays")
    fmu.instantiate()
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    t, h = 0.0, 1e-3
    for _ in range(40):
        fmu.setFloat64([vr["seat.az"]], [10 * G * np.sin(np.pi * t / 0.05)])
        fmu.doStep(t, h)
        t += h
    for name, _, _, elements in arrays:
        got = fmu.getFloat64([vr[name]], nValues=len(elements))
        assert list(got) == list(fmu.getFloat64([vr[e] for e in elements])), name
    fz = fmu.getFloat64([vr["joints.Fz"]], nValues=7)
    assert min(fz) > 500.0  # the pulse compresses every level
    assert fmu.getFloat64([vr["time"]])[0] == pytest.approx(0.04, abs=1e-12)
    fmu.terminate()
    fmu.freeInstance()


def test_fmi3_outputs_have_no_direct_feedthrough(fmu_dir):
    md = read_model_description(str(fmu_dir / "LumbarSpine_fmi3.fmu"))
    names = {u.variable.name for u in md.outputs}
    assert names == set(output_names(lumbar_spine_variables())) | {a[0] for a in lumbar_spine_arrays()}
    assert all(u.dependencies == [] for u in md.outputs)


@pytest.fixture(scope="module")
def hosts(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("fmi3_host")
    return tmp, compile_host("linux64", tmp), compile_host("linux64", tmp, "3.0")


def _start(u) -> list[str]:
    return [f"instantiate a {u.guid} {u.resources_uri} 1", "setup 0", "enter", "exit"]


def test_fmi3_c_host_runs_the_twin_as_the_fmi2_host_runs_the_original(fmu_dir, hosts):
    tmp, host2, host3 = hosts
    u2 = unzip(fmu_dir / "LumbarSpine.fmu", tmp / "u2")
    u3 = unzip(fmu_dir / "LumbarSpine_fmi3.fmu", tmp / "u3")
    runs = []
    for host, u in ((host2, u2), (host3, u3)):
        pulse = f"pulse {u.vr['seat.az']} {u.vr['T12L1.Fz']} 0.0001 1000 {10 * G!r} 0.05"
        r = run_host(host, u.library("linux64"), _start(u) + [pulse, "terminate", "free"], tmp)
        assert r.returncode == 0 and r.lines[-1] == "END", (r.lines[-5:], r.stderr)
        runs.append(r.calls("out"))
    assert len(runs[0]) == 1000 and runs[0] == runs[1]  # %.17g text: bit for bit
    assert "LumbarSpine_fmi3 instantiated (native" in "\n".join(run_host(
        host3, u3.library("linux64"), _start(u3), tmp).log)


def test_fmi3_host_reads_arrays_and_is_refused_event_mode(fmu_dir, hosts):
    tmp, _, host3 = hosts
    u = unzip(fmu_dir / "LumbarSpine_fmi3.fmu", tmp / "u3b")
    fz = u.vr["joints.Fz"]
    script = _start(u) + [f"pulse {u.vr['seat.az']} {u.vr['T12L1.Fz']} 0.001 30 {10 * G!r} 0.05",
                          f"getarray {fz} 7", f"getreal {u.vr['T12L1.Fz']}", f"getarray {fz} 6", "eventmode",
                          f"getreal {u.vr['time']}", f"setreal {u.vr['time']} 1.0", "step 0.03 0.001"]
    r = run_host(host3, u.library("linux64"), script, tmp)
    assert r.lines[-1] == "END", r.lines[-5:]
    full, short = r.calls("getarray")
    assert full[0] == "0" and len(full) == 8 and full[2] == r.calls("getreal")[0][1]  # element 1: T12/L1
    assert short == ["3"] and r.statuses("eventmode") == [3]
    log = "\n".join(r.log)
    assert "6 values given for value references that take 7" in log and "no event mode" in log
    assert float(r.calls("getreal")[1][1]) == pytest.approx(0.03)
    assert r.statuses("setreal") == [3] and "time is the independent variable" in log
    assert r.statuses("step") == [0]  # refusals change nothing: the instance steps on


@pytest.mark.skipif(wine() is None, reason="wine is not installed (Debian wine64; .ci/run installs it)")
def test_fmi3_windows_dll_under_wine(fmu_dir, hosts):
    tmp, _, host3 = hosts
    win_host = compile_host("win64", tmp, "3.0")
    u = unzip(fmu_dir / "LumbarSpine_fmi3.fmu", tmp / "u3w")
    pulse = f"pulse {u.vr['seat.az']} {u.vr['T12L1.Fz']} 0.001 100 {10 * G!r} 0.05"
    script = [f"instantiate a {u.guid} EMPTY 0", "setup 0", "enter", "exit", pulse]
    win = run_host(win_host, u.library("win64"), script, tmp)
    lin = run_host(host3, u.library("linux64"), script, tmp)
    a = np.array([float(v) for _, v in win.calls("out")])
    b = np.array([float(v) for _, v in lin.calls("out")])
    assert len(a) == len(b) == 100, (win.lines[-5:], win.stderr[-2000:])
    assert float(np.max(np.abs(a - b)) / np.max(np.abs(b))) < 1e-8


@pytest.mark.skipif(shutil.which("nm") is None, reason="binutils (nm) is not installed; .ci/run installs it")
def test_fmi3_binary_exports_only_fmi3_functions(fmu_dir, tmp_path):
    u = unzip(fmu_dir / "LumbarSpine_fmi3.fmu", tmp_path / "u")
    exported = subprocess.run(["nm", "-D", "--defined-only", str(u.library("linux64"))], capture_output=True,
                              text=True, check=True).stdout
    names = [ln.split()[-1] for ln in exported.splitlines() if ln.strip()]
    assert "fmi3DoStep" in names and "fmi3InstantiateCoSimulation" in names
    assert all(n.startswith("fmi3") for n in names), names
