"""pythonfmu-backend FMU benchmark: fmpy wall time, per-doStep overhead, first instantiation cold
and warm (the native FMUs: bench_native.py).

Run: python benchmarks/bench_fmu.py [--fmu PATH]
- fmpy simulate_fmu of 300 ms at 1 ms and 0.1 ms communication steps (full model, M50);
- per-doStep cost beyond the model's own integration (fmpy low-level loop, doStep only);
- first instantiation (fmi2Instantiate ... exitInitializationMode) in a new process with an empty
  Numba cache (cold: compiles) and again with that cache filled (warm).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

FIRST = r"""
import json, sys, time
t0 = time.perf_counter()
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
md = read_model_description(sys.argv[1]); d = extract(sys.argv[1])
t1 = time.perf_counter()
f = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="LumbarSpine", instanceName="x")
f.instantiate(); f.setupExperiment(startTime=0.0); f.enterInitializationMode(); f.exitInitializationMode()
t2 = time.perf_counter()
f.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
t3 = time.perf_counter()
f.terminate(); f.freeInstance()
print(json.dumps({"instantiate_s": t2 - t1, "first_step_s": t3 - t2}))
"""


def first_instantiation(fmu: Path, cache: str) -> dict:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
    p = subprocess.run([sys.executable, "-c", FIRST, str(fmu)], capture_output=True, text=True, env=env,
                       timeout=600)
    if p.returncode != 0:
        raise RuntimeError(p.stderr[-2000:])
    return json.loads([ln for ln in p.stdout.splitlines() if ln.startswith("{")][-1])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--fmu", default=None)
    a = ap.parse_args()
    from lumbar_fmu.fmi.build import build_lumbar_spine
    from lumbar_fmu.fmi.fmpy_run import simulate_pulse

    tmp = Path(tempfile.mkdtemp(prefix="bench_fmu_"))
    fmu = Path(a.fmu) if a.fmu else build_lumbar_spine(tmp, backend="pythonfmu")
    pulse = "halfsine:10g:100ms"
    simulate_pulse(fmu, pulse, stop_time=0.01)  # warm the process
    print(f"LumbarSpine.fmu (defaults: M50, relaxed, muscles and IAP on), pulse {pulse}, 300 ms simulated")
    t = time.perf_counter()
    simulate_pulse(fmu, pulse, stop_time=0.0, output_interval=1e-3)
    fixed = time.perf_counter() - t
    print(f"  fmpy simulate_fmu fixed cost (extract, instantiate, initialise; stop_time 0): {fixed:.3f} s")
    few = ["T12L1.Fz", "L5S1.Fz", "risk.T12L1", "DRIz", "seat.Fz"]
    for h in (1e-3, 1e-4):
        for label, outputs in (("all 31 outputs", None), ("5 outputs", few)):
            ts = []
            for _ in range(3):
                t = time.perf_counter()
                kw = {} if outputs is None else {"output": outputs}
                simulate_pulse(fmu, pulse, stop_time=0.3, output_interval=h, **kw)
                ts.append(time.perf_counter() - t)
            w = min(ts)
            print(f"  fmpy simulate_fmu, communication step {h * 1e3:g} ms, {label} recorded: "
                  f"{w:.3f} s wall, {0.3 / w:.1f}x real time; stepping alone {w - fixed:.3f} s, "
                  f"{0.3 / (w - fixed):.1f}x real time")

    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    f = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)), modelIdentifier="LumbarSpine",
                  instanceName="b")
    f.instantiate()
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    from lumbar_fmu.model.occupant import Occupant
    from lumbar_fmu.solve.simulation import Simulation

    sim = Simulation(Occupant("M50", "relaxed").model("seated"))  # the FMU's default occupant
    sim.advance_hold(1e-3, 10.0, 0.0)
    sim.advance_hold(1e-4, 10.0, 0.0)
    t = 0.0
    for h in (1e-3, 1e-4):
        n = int(0.3 / h)
        t0 = time.perf_counter()
        for _ in range(n):
            f.setReal([vr["seat.az"]], [10.0])
            f.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
        fmu_w = (time.perf_counter() - t0) / n
        t0 = time.perf_counter()
        for _ in range(n):
            sim.advance_hold(h, 10.0, 0.0)
        core_w = (time.perf_counter() - t0) / n
        print(f"  per doStep at {h * 1e3:g} ms: {fmu_w * 1e6:.1f} us through FMI "
              f"(model core alone {core_w * 1e6:.1f} us; FMI + pythonfmu + our wrapper "
              f"{(fmu_w - core_w) * 1e6:.1f} us)")
    f.terminate()
    f.freeInstance()

    cache = tempfile.mkdtemp(prefix="numba_cache_")
    cold = first_instantiation(fmu, cache)
    warm = first_instantiation(fmu, cache)
    print(f"  first instantiation in a new process: cold (empty Numba cache) "
          f"{cold['instantiate_s']:.2f} s, warm {warm['instantiate_s']:.2f} s; first doStep "
          f"{cold['first_step_s'] * 1e3:.1f} / {warm['first_step_s'] * 1e3:.1f} ms")
    print("targets: >= 25x real time at a 1 ms communication step")
    _ = np


if __name__ == "__main__":
    main()
