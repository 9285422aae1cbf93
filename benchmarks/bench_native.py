"""Native FMU benchmark: build time, cold start, per-doStep FMI overhead and real-time factors, with
the pythonfmu backend's figures beside them (the same machine, the same run).

Run: python benchmarks/bench_native.py
- ``lumbar-fmu build`` of every FMU for linux64 and win64 with an empty object cache (the engines
  compiled) and with it filled (linked only);
- the C host (tests/integration/fmi/native/host.c, compiled with ziglang) in a fresh process with
  an empty environment: fmi2Instantiate ... fmi2ExitInitializationMode, five times;
- full model (M50, relaxed, muscles and IAP) in the C host: 300 ms at 1 ms and 0.1 ms communication
  steps, the FMI 2.0 FMU and its FMI 3.0 twin (the host's FMI 3.0 build); the FMI overhead per
  doStep: a run of one internal step per doStep against the same internal
  steps in one doStep;
- fmpy.simulate_fmu, 300 ms at 1 ms; libcosim, stroking seat + occupant at 0.1 ms.
Targets (issue 10): build <= 60 s; cold start <= 50 ms; overhead <= 0.5 us; C host >= 50x real time;
fmpy >= 25x; libcosim >= 3x.
"""
from __future__ import annotations

import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests" / "integration" / "fmi"))


def timed(fn) -> tuple[float, object]:
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def main() -> None:
    from native_host import compile_host, run_host, unzip

    from lumbar_fmu.fmi.build import build_all, build_lumbar_spine, build_seat
    from lumbar_fmu.fmi.cosim import cosim
    from lumbar_fmu.fmi.fmpy_run import simulate_pulse

    tmp = Path(tempfile.mkdtemp(prefix="bench_native_"))
    # cold: a new process with empty Numba and object caches (a fresh install's first build)
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp / "numba"), LUMBAR_FMU_CACHE=str(tmp / "cold_cache"))
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "lumbar_fmu", "build", "--out", str(tmp / "cold"), "--json"], env=env,
                   check=True, capture_output=True)
    cold = time.perf_counter() - t
    os.environ["LUMBAR_FMU_CACHE"] = str(tmp / "cache")
    numba_warm, _ = timed(lambda: build_all(tmp / "numba_warm"))
    warm, _ = timed(lambda: build_all(tmp / "fmus"))
    print(f"lumbar-fmu build, every FMU (5 FMUs and their FMI 3.0 twins x linux64 + win64, OSP structures, 4 SSP "
          f"packages, 4 nested FMUs): "
          f"{cold:.1f} s cold (empty Numba and object caches), {numba_warm:.1f} s with Numba's cache filled, "
          f"{warm:.1f} s with the compiled engines cached too; target <= 60 s")
    fmus = tmp / "fmus"
    py = tmp / "pythonfmu"
    build_lumbar_spine(py, backend="pythonfmu")
    build_seat("stroking", py, backend="pythonfmu")

    host = compile_host("linux64", tmp)
    u = unzip(fmus / "LumbarSpine.fmu", tmp / "spine")
    init = [f"instantiate a {u.guid} {u.resources_uri} 0", "setup 0", "enter", "exit"]
    starts = []
    for _ in range(5):
        r = run_host(host, u.library("linux64"), [f"time_instantiate a {u.guid} {u.resources_uri}"], tmp)
        starts.append(float(r.calls("instantiate_s")[0][0]))
    print(f"C host, fresh process, env -i: instantiate + initialise (static equilibrium) "
          f"{min(starts) * 1e3:.1f} ms min, {statistics.median(starts) * 1e3:.1f} ms median of 5; target <= 50 ms")

    az = u.vr["seat.az"]
    host3 = compile_host("linux64", tmp, "3.0")
    u3 = unzip(fmus / "LumbarSpine_fmi3.fmu", tmp / "spine3")
    init3 = [f"instantiate a {u3.guid} {u3.resources_uri} 0", "setup 0", "enter", "exit"]
    for h in (1e-3, 1e-4):
        n = int(round(0.3 / h))
        per = {"2.0": math.inf, "3.0": math.inf}
        for _ in range(7):  # the two versions interleaved, so that both see the same machine
            for version, hst, unz, start in (("2.0", host, u, init), ("3.0", host3, u3, init3)):
                r = run_host(hst, unz.library("linux64"), start + [f"bench {unz.vr['seat.az']} {h!r} {n}"], tmp)
                per[version] = min(per[version], float(r.calls("bench")[0][0]))
        print(f"C host, full model, 300 ms at {h * 1e3:g} ms (best of 7): FMI 2.0 {per['2.0'] * 1e6:.2f} us per "
              f"doStep, {h / per['2.0']:.0f}x real time (target >= 50x); FMI 3.0 twin {per['3.0'] * 1e6:.2f} us, "
              f"{h / per['3.0']:.0f}x (FMI 3.0 / 2.0 time {per['3.0'] / per['2.0']:.2f})")
    # the FMI layer's own cost: the same steps through fmi2SetReal + fmi2DoStep and straight into the
    # engine, timed in C in one process (a copy of the binary built with LUMBAR_BENCH)
    import ctypes

    from fmpy.fmi2 import FMU2Slave

    from lumbar_fmu.fmi.build import _module

    nb = _module()._native()
    bench_fmu = nb.build_native(nb.lumbar_spine("bench", {"startTime": 0.0, "stopTime": 0.3, "stepSize": 1e-3}),
                                tmp / "bench", platforms=("linux64",), defines=("LUMBAR_BENCH",))
    ub = unzip(bench_fmu, tmp / "bench_unzipped")
    for h in (50e-6, 1e-4, 1e-3):
        n = int(round(0.3 / h))
        per = {}
        for engine_only in (1, 0) * 4:
            f = FMU2Slave(guid=ub.guid, unzipDirectory=str(ub.root), modelIdentifier="LumbarSpine", instanceName="b")
            f.instantiate()
            f.setupExperiment(startTime=0.0)
            f.enterInitializationMode()
            f.exitInitializationMode()
            fn = f.dll.lumbar_bench
            fn.restype = ctypes.c_double
            fn.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_uint, ctypes.c_double, ctypes.c_double, ctypes.c_int]
            s = fn(f.component, engine_only, az, 10.0, h, n) / n
            per[engine_only] = min(per.get(engine_only, s), s)
            f.terminate()
            f.freeInstance()
        print(f"FMI layer per doStep at {h * 1e6:g} us: {per[0] * 1e6:.3f} us through fmi2SetReal + fmi2DoStep, "
              f"{per[1] * 1e6:.3f} us in the engine alone: {(per[0] - per[1]) * 1e6:.3f} us of FMI overhead; "
              "target <= 0.5 us")

    for name, folder in (("native", fmus), ("pythonfmu", py)):
        fmu = folder / "LumbarSpine.fmu"
        simulate_pulse(fmu, "halfsine:10g:100ms", stop_time=0.01)
        w = min(timed(lambda fmu=fmu: simulate_pulse(fmu, "halfsine:10g:100ms", stop_time=0.3,
                                                     output_interval=1e-3))[0] for _ in range(3))
        print(f"fmpy.simulate_fmu ({name}), 300 ms at 1 ms, end to end: {w:.3f} s, {0.3 / w:.1f}x real time; "
              "target >= 25x (native)")

    for name, folder in (("native", fmus), ("pythonfmu", py)):
        cosim("halfsine:10g:50ms", "stroking", step=1e-4, fmu_dir=folder, duration=0.01)
        w, _ = timed(lambda folder=folder: cosim("halfsine:10g:50ms", "stroking", step=1e-4, fmu_dir=folder,
                                                 duration=0.3))
        print(f"libcosim ({name}), stroking seat + occupant, 300 ms at 0.1 ms: {w:.2f} s, {0.3 / w:.2f}x real "
              "time; target >= 3x (native)")


if __name__ == "__main__":
    main()
