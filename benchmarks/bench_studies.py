"""Study benchmark: full-model cases per minute on this machine, serially and through Dask.

Run: python benchmarks/bench_studies.py [--cases N] [--serial-cases M] [--workers W] [--json]
A case is the seated M50/F50/F85 occupant with muscles and IAP for 200 ms of a half-sine (issue 6's
"200 ms each, full model"). Two kinds of study:

- population/seat sweep: few distinct models (3 subjects x 2 seats), many pulses: each process
  builds and equilibrates a model once and then only integrates;
- the sensitivity study: the study's sub-failure experiment (potted spine, 40 ms, muscles and
  IAP) with the 28 variables sampled, every case a different model, so each case also builds its
  model and solves its static equilibrium; its step (25 us) is the one stable at the stiffest
  corner of the ranges.

Prints cases per minute serially (one process) and through a Dask LocalCluster (one single-threaded
worker per core, chunks of 100 cases, results to Parquet), wall times including the cluster's
start, the rate after the cluster's start (``execute``'s ``cases_per_min_after_startup``), and
the Dask overhead per core: 1 - (Dask rate / workers) / serial rate. Targets (issue 14): 40,000
sweep and 30,000 sensitivity cases per minute through Dask on 2 cores, overhead under 10 %.
``--json``: the figures as one JSON object (what ``before_after.py`` compares).
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import tempfile
import time

from lumbar_fmu.studies.execution import execute


def sweep_cases(n: int) -> list[dict]:
    base = [{"experiment": "seated", "pulse": "halfsine:{g}g:100ms", "g": 4 + (k % 27), "subject": s,
             "seat": seat, "duration": 0.2}
            for k in range(27) for s in ("M50", "F50", "F85") for seat in ("rigid", "stroking")]
    return [dict(base[i % len(base)], case=i) for i in range(n)]


def sensitivity_cases(n: int) -> list[dict]:
    from lumbar_fmu.studies.sensitivity import sensitivity_cases as study

    return study(n, 1, "subfailure", subject="M50", activation="relaxed", muscles=True, iap=True)


def measure(cases, scheduler, workers, tmp):
    out = os.path.join(tmp, f"{scheduler or 'dask'}-{len(cases)}-{time.time_ns()}")
    t0 = time.perf_counter()
    df, info = execute(cases, out, scheduler=scheduler, workers=workers, progress=False)
    wall = time.perf_counter() - t0
    info["failed"] = int((df["status"] != 0).sum())  # counted in the rate: each was tried
    shutil.rmtree(out, ignore_errors=True)
    return len(cases) / wall * 60.0, wall, info


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=20000, help="cases through Dask (default 20000)")
    ap.add_argument("--serial-cases", type=int, default=3000, help="cases run serially (default 3000)")
    ap.add_argument("--workers", type=int, default=os.cpu_count())
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="bench_studies_")
    say = (lambda *x: None) if a.json else print
    figures = {}
    say(f"{os.cpu_count()} cores; Dask LocalCluster with {a.workers} worker processes")
    say(f"{'study':>18}  {'mode':>6}  {'cases':>6}  {'wall (s)':>8}  {'cases/min':>9}  {'per core':>8}")
    for label, make in (("population sweep", sweep_cases), ("sensitivity study", sensitivity_cases)):
        measure(make(50), "serial", 1, tmp)  # warm: Numba cache loaded, models cached
        s_rate, s_wall, s_info = measure(make(a.serial_cases), "serial", 1, tmp)
        say(f"{label:>18}  {'serial':>6}  {a.serial_cases:>6}  {s_wall:8.1f}  {s_rate:9.0f}  {s_rate:8.0f}   "
            f"{s_info['failed']} cases failed")
        n = a.cases if label == "population sweep" else max(a.cases // 4, 200)
        d_rate, d_wall, info = measure(make(n), None, a.workers, tmp)
        per_core = d_rate / info["workers"]
        steady = info["cases_per_min_after_startup"]
        overhead = 100 * (1 - per_core / s_rate)
        say(f"{label:>18}  {'dask':>6}  {n:>6}  {d_wall:8.1f}  {d_rate:9.0f}  {per_core:8.0f}   "
            f"Dask overhead per core {overhead:.0f} % (cluster start included; "
            f"{steady:.0f} cases/min after it, {100 * (1 - steady / info['workers'] / s_rate):.0f} %); "
            f"{info['failed']} cases failed")
        figures.update({f"{label} serial, cases/min": s_rate, f"{label} dask, cases/min": d_rate,
                        f"{label} dask after start, cases/min": steady,
                        f"{label} dask overhead per core, %": overhead})
    shutil.rmtree(tmp, ignore_errors=True)
    if a.json:
        print(json.dumps(figures))


if __name__ == "__main__":
    main()
