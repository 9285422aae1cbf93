"""Property-based: random FMI 2.0 call sequences on each FMU from an adversarial host (hypothesis, in
a subprocess so that a crash is seen as one): calls out of order, bad values, outputs set, states
garbled, and calls that go on after fmi2Error or fmi2Fatal (which FMI 2.0 forbids the host). The host
never dies, every refusal comes with a log message, and a clean instance afterwards still gives
finite outputs. The FMI 3.0 twins get the same in FMI 3.0 calls (fmpy's FMU3Slave), arrays and
event mode included.

Before ``pythonfmu_adapter._fatal_safe`` these sequences crashed the host (SIGSEGV) after a few
fatal statuses: pythonfmu 0.7 released its slave objects twice per fatal status."""
from __future__ import annotations

import math

import pytest
from fmu_host import HEADER, in_subprocess

SEQUENCES = """
import math, sys
from hypothesis import HealthCheck, given, settings, strategies as st

md_host = Host(FMU_PATH, "probe", init=False)
NAMES = {t: [n for n, ty in md_host.types.items() if ty == t] for t in ("Real", "Integer", "Boolean")}
UNZIP = md_host.unzipdir
md_host.fmu.freeInstance()

reals = st.sampled_from([0.0, 1.0, -1.0, 9.80665, 50.0, 1e5, -1e5, 1e300, math.nan, math.inf, -math.inf, 5e-324])
steps = st.sampled_from([1e-3, 5e-4, 1e-4, 0.0, -1e-3, 5e-324, 1e-9, 10.0, 11.0, math.nan, math.inf])
call = st.one_of(
    st.tuples(st.just("setup")), st.tuples(st.just("enter")), st.tuples(st.just("exit")),
    st.tuples(st.just("step"), steps), st.tuples(st.just("step_at"), st.sampled_from([-1.0, 0.5, 1e9])),
    st.tuples(st.just("set_real"), st.sampled_from(NAMES["Real"]), reals),
    st.tuples(st.just("set_int"), st.sampled_from(NAMES["Integer"] or ["none"]),
              st.sampled_from([-1, 0, 1, 2, 3, 7, 2**31 - 1])),
    st.tuples(st.just("set_bool"), st.sampled_from(NAMES["Boolean"] or ["none"]), st.booleans()),
    st.tuples(st.just("get"), st.sampled_from(NAMES["Real"])),
    st.tuples(st.just("reset")), st.tuples(st.just("terminate")),
    st.tuples(st.just("get_state")), st.tuples(st.just("set_state")),
    st.tuples(st.just("serialise")), st.tuples(st.just("deserialise"), st.sampled_from([b"", b"x" * 5, b"{}"])),
)
done = {"sequences": 0, "fatal": 0, "refused": 0, "ok_after": []}


def play(h, c, states):
    f = h.fmu
    kind = c[0]
    if kind == "setup":
        f.setupExperiment(startTime=0.0)
    elif kind == "enter":
        f.enterInitializationMode()
    elif kind == "exit":
        f.exitInitializationMode()
    elif kind == "step":
        f.doStep(currentCommunicationPoint=h.t, communicationStepSize=c[1])
        h.t += c[1]
    elif kind == "step_at":
        f.doStep(currentCommunicationPoint=c[1], communicationStepSize=1e-3)
    elif kind == "set_real":
        f.setReal([h.vr[c[1]]], [c[2]])
    elif kind == "set_int" and c[1] in h.vr:
        f.setInteger([h.vr[c[1]]], [c[2]])
    elif kind == "set_bool" and c[1] in h.vr:
        f.setBoolean([h.vr[c[1]]], [c[2]])
    elif kind == "get":
        f.getReal([h.vr[c[1]]])
    elif kind == "reset":
        f.reset()
        h.t = 0.0
    elif kind == "terminate":
        f.terminate()
    elif kind == "get_state":
        states.append(f.getFMUstate())
    elif kind == "set_state" and states:
        f.setFMUstate(states[-1])
    elif kind == "serialise" and states:
        f.deSerializeFMUstate(f.serializeFMUstate(states[-1]))
    elif kind == "deserialise":
        f.setFMUstate(f.deSerializeFMUstate(c[1]))


@settings(max_examples=N, derandomize=True, database=None, deadline=None,
          suppress_health_check=list(HealthCheck))
@given(seq=st.lists(call, max_size=12))
def sequences(seq):
    print(repr(seq), file=sys.stderr, flush=True)  # a crash leaves its sequence as the last line
    h = Host(FMU_PATH, "abused", unzipdir=UNZIP, init=False)
    states = []
    for c in seq:
        logged = len(h.log)
        try:
            play(h, c, states)
        except Exception as e:
            status = getattr(e, "status", None)
            assert status in (2, 3, 4), (c, repr(e))  # discard, error or fatal: never a Python error
            assert len(h.log) > logged, ("refused without a message", c)
            done["refused"] += 1
            done["fatal"] += status == 4
    h.fmu.freeInstance()
    done["sequences"] += 1


sequences()
# the process still runs a clean instance after all that
g = Host(FMU_PATH, "clean", unzipdir=UNZIP)
for _ in range(20):
    g.step(1e-3)
done["ok_after"] = [g.get(n) for n in NAMES["Real"] if n.endswith(".Fz") or n.endswith(".az")]
g.close()
print(json.dumps(done))
"""


@pytest.mark.parametrize("fmu", ["LumbarSpine.fmu", "SeatStroking.fmu"])
def test_random_call_sequences_never_kill_the_host(backend_dir, backend, fmu):
    r = in_subprocess(SEQUENCES.replace("N,", "100,"), backend_dir / fmu, HEADER)
    assert r["sequences"] == 100 and r["refused"] > 40
    # the native FMUs never give fmi2Fatal; pythonfmu 0.7 gives it for any Python exception
    assert r["fatal"] == 0 if backend == "native" else r["fatal"] > 10
    assert r["ok_after"] and all(math.isfinite(v) and abs(v) < 1e6 for v in r["ok_after"])


#: the same adversarial host for the FMI 3.0 twins (fmpy's FMU3Slave, its log captured)
SEQUENCES3 = """
import json, math, sys
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave
from hypothesis import HealthCheck, given, settings, strategies as st

md = read_model_description(FMU_PATH)
UNZIP = extract(FMU_PATH)
VR = {v.name: v.valueReference for v in md.modelVariables}
NAMES = {t: [v.name for v in md.modelVariables if v.type == t and not v.dimensions and v.causality != "independent"]
         for t in ("Float64", "Int32", "Boolean")}
ARRAYS = [(v.name, int(v.dimensions[0].start)) for v in md.modelVariables if v.dimensions]
LOG = []


def logger(env, status, category, message):
    LOG.append((status, message.decode() if message else ""))


def new(name):
    f = FMU3Slave(guid=md.guid, unzipDirectory=UNZIP, modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName=name)
    f.instantiate(logMessage=logger)
    return f


reals = st.sampled_from([0.0, 1.0, -1.0, 9.80665, 50.0, 1e5, -1e5, 1e300, math.nan, math.inf, -math.inf, 5e-324])
steps = st.sampled_from([1e-3, 5e-4, 1e-4, 0.0, -1e-3, 5e-324, 1e-9, 10.0, 11.0, math.nan, math.inf])
call = st.one_of(
    st.tuples(st.just("enter"), st.sampled_from([0.0, math.nan])), st.tuples(st.just("exit")),
    st.tuples(st.just("step"), steps), st.tuples(st.just("step_at"), st.sampled_from([-1.0, 0.5, 1e9])),
    st.tuples(st.just("set_real"), st.sampled_from(NAMES["Float64"] + ["time"]), reals),
    st.tuples(st.just("set_int"), st.sampled_from(NAMES["Int32"] or ["none"]),
              st.sampled_from([-1, 0, 1, 2, 3, 7, 2**31 - 1])),
    st.tuples(st.just("set_bool"), st.sampled_from(NAMES["Boolean"] or ["none"]), st.booleans()),
    st.tuples(st.just("get"), st.sampled_from(NAMES["Float64"] + ["time"])),
    st.tuples(st.just("get_array"), st.sampled_from(ARRAYS or [("none", 1)]), st.sampled_from([-1, 0, 1])),
    st.tuples(st.just("reset")), st.tuples(st.just("terminate")), st.tuples(st.just("event")),
    st.tuples(st.just("get_state")), st.tuples(st.just("set_state")),
    st.tuples(st.just("serialise")), st.tuples(st.just("deserialise"), st.sampled_from([b"", b"x" * 5, b"{}"])),
)
done = {"sequences": 0, "error": 0, "refused": 0, "ok_after": []}


def play(f, c, states, t):
    kind = c[0]
    if kind == "enter":
        f.enterInitializationMode(startTime=c[1])
    elif kind == "exit":
        f.exitInitializationMode()
    elif kind == "step":
        f.doStep(t[0], c[1])
        t[0] += c[1]
    elif kind == "step_at":
        f.doStep(c[1], 1e-3)
    elif kind == "set_real":
        f.setFloat64([VR[c[1]]], [c[2]])
    elif kind == "set_int" and c[1] in VR:
        f.setInt32([VR[c[1]]], [c[2]])
    elif kind == "set_bool" and c[1] in VR:
        f.setBoolean([VR[c[1]]], [c[2]])
    elif kind == "get":
        f.getFloat64([VR[c[1]]])
    elif kind == "get_array" and c[1][0] in VR:
        f.getFloat64([VR[c[1][0]]], nValues=c[1][1] + c[2])
    elif kind == "reset":
        f.reset()
        t[0] = 0.0
    elif kind == "terminate":
        f.terminate()
    elif kind == "event":
        f.enterEventMode()
    elif kind == "get_state":
        states.append(f.getFMUState())
    elif kind == "set_state" and states:
        f.setFMUState(states[-1])
    elif kind == "serialise" and states:
        f.setFMUState(f.deserializeFMUState(f.serializeFMUState(states[-1])))
    elif kind == "deserialise":
        f.setFMUState(f.deserializeFMUState(c[1]))


@settings(max_examples=N, derandomize=True, database=None, deadline=None,
          suppress_health_check=list(HealthCheck))
@given(seq=st.lists(call, max_size=12))
def sequences(seq):
    print(repr(seq), file=sys.stderr, flush=True)  # a crash leaves its sequence as the last line
    f = new("abused")
    states, t = [], [0.0]
    for c in seq:
        logged = len(LOG)
        try:
            play(f, c, states, t)
        except Exception as e:
            status = getattr(e, "status", None)
            assert status in (2, 3), (c, repr(e))  # discard or error: never fatal, never a Python error
            assert len(LOG) > logged, ("refused without a message", c)
            done["refused"] += 1
            done["error"] += status == 3
    f.freeInstance()
    done["sequences"] += 1


sequences()
# the process still runs a clean instance after all that
g = new("clean")
g.enterInitializationMode(startTime=0.0)
g.exitInitializationMode()
for k in range(20):
    g.doStep(k * 1e-3, 1e-3)
done["ok_after"] = [g.getFloat64([VR[n]])[0] for n in NAMES["Float64"] if n.endswith(".Fz") or n.endswith(".az")]
g.terminate()
g.freeInstance()
print(json.dumps(done))
"""


@pytest.mark.parametrize("fmu", ["LumbarSpine_fmi3.fmu", "SeatStroking_fmi3.fmu"])
def test_random_fmi3_call_sequences_never_kill_the_host(fmu_dir, fmu):
    r = in_subprocess(SEQUENCES3.replace("N,", "100,"), fmu_dir / fmu)
    assert r["sequences"] == 100 and r["refused"] > 40 and r["error"] > 20
    assert r["ok_after"] and all(math.isfinite(v) and abs(v) < 1e6 for v in r["ok_after"])
