"""Core benchmark: integrator cost, real-time factor, and speed-up over the SciPy reference.

Run: python benchmarks/bench_core.py [--repeat N] [--no-scipy] [--json]
Prints us per integrator step, the real-time factor of a 200 ms pulse on one core, the ratio to
scipy.integrate.solve_ivp on the same equations (tight tolerance, as the tests use it), and the
wall time of a whole ``lumbar_fmu.run`` of a 250 ms case after its first call (model and
equilibrium cached, every step recorded). ``--json``: the figures as one JSON object (what
``before_after.py`` compares).
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np

from lumbar_fmu.experiments.potted import sacral_acceleration
from lumbar_fmu.experiments.pulses import parse_pulse
from lumbar_fmu.experiments.seated import run
from lumbar_fmu.model.occupant import Occupant
from lumbar_fmu.solve.reference import integrate
from lumbar_fmu.solve.simulation import Simulation

PULSE = "halfsine:10g:100ms"
DURATION = 0.200


def best(fn, repeat):
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return min(ts)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--no-scipy", action="store_true", help="skip the SciPy reference (slow)")
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    a = ap.parse_args()
    p = parse_pulse(PULSE)
    rows = []
    cases = (("seated bare", "seated", Occupant("M50", "none", muscles=False, iap=False)),
             ("seated full", "seated", Occupant("M50", "relaxed")),
             ("potted bare", "potted", Occupant("M50", "none", muscles=False, iap=False)))
    for label, boundary, occ in cases:
        model = occ.model(boundary)
        sim = Simulation(model)
        n = int(round(DURATION / sim.dt))
        t = np.arange(n + 1) * sim.dt
        ain = np.zeros((n + 1, 2))
        if boundary == "seated":
            ain[:, 0] = p.az(t)
            az = (lambda tt: float(p.az(tt)))
        else:
            ain[:, 0] = sacral_acceleration(t, 3e-3, dt=sim.dt)
            az = (lambda tt: float(sacral_acceleration(np.asarray(tt), 3e-3)))
        sim.advance(ain[:3])  # compiled / loaded from cache

        def once():
            sim.reset()
            assert sim.advance(ain) == 0

        wall = best(once, a.repeat)
        ref = float("nan")
        if not a.no_scipy:
            t_ref = time.perf_counter()
            integrate(model, az, lambda tt: 0.0, DURATION, rtol=1e-9, atol=1e-11)
            ref = time.perf_counter() - t_ref
        rows.append((label, sim.dt, n, wall, ref))
    run(PULSE)  # the first call builds and caches the model
    whole = best(lambda: run(PULSE), a.repeat)
    if a.json:
        figures = {f"{b} us/step": wall / n * 1e6 for b, dt, n, wall, ref in rows}
        figures["run() 250 ms case, ms"] = whole * 1e3
        print(json.dumps(figures))
        return
    print(f"pulse {PULSE}, {DURATION * 1e3:.0f} ms simulated, M50, one core, best of {a.repeat}")
    print(f"{'model':>12} {'dt (us)':>8} {'steps':>7} {'us/step':>8} {'wall (ms)':>10} "
          f"{'x real time':>12} {'scipy (s)':>10} {'speed-up':>9}")
    for b, dt, n, wall, ref in rows:
        print(f"{b:>12} {dt * 1e6:8.0f} {n:7d} {wall / n * 1e6:8.3f} {wall * 1e3:10.3f} "
              f"{DURATION / wall:12.0f} {ref:10.2f} {ref / wall:9.0f}")
    print(f"whole run() of {PULSE} (250 ms, every step recorded), after its first call: {whole * 1e3:.2f} ms, "
          f"{0.25 / whole:.0f}x real time")
    print("targets: seated bare >= 200x real time (200 ms in < 1 ms) and >= 100x faster than scipy; "
          "seated full (muscles + IAP) >= 50x (< 4 ms); run() of a 250 ms case <= 6 ms. Steps: each model's default")


if __name__ == "__main__":
    main()
