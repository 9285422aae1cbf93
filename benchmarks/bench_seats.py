"""Seat benchmark: the coupled seat-occupant solve three ways.

Run: python benchmarks/bench_seats.py [--repeat N] [--pulse P]
Prints, per seat, the real-time factor of the monolithic coupled solve (the core alone, and the
whole ``run`` call with its set-up), the libcosim co-simulation's wall time at the recommended
communication step, and the nested FMU's wall time in fmpy. Target (issue 5): the monolithic
coupled run at least 50x faster than real time.
"""
from __future__ import annotations

import argparse
import tempfile
import time

import numpy as np
from bench_core import best

from lumbar_fmu.experiments.pulses import parse_pulse
from lumbar_fmu.experiments.seated import run
from lumbar_fmu.fmi.build import build_all
from lumbar_fmu.fmi.cosim import COSIM_STEP, cosim
from lumbar_fmu.model.occupant import Occupant
from lumbar_fmu.parameters.constants import RUN_TAIL as TAIL
from lumbar_fmu.solve.simulation import Simulation
from seats.parameters import KINDS


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=10)
    ap.add_argument("--pulse", default="faa-27.562-b1")
    a = ap.parse_args()
    p = parse_pulse(a.pulse)
    duration = p.duration + TAIL
    fmus = tempfile.mkdtemp(prefix="bench_seats_")
    build_all(fmus)
    print(f"floor pulse {p.name}, {duration * 1e3:.0f} ms simulated, M50 relaxed (muscles + IAP)")
    print(f"{'seat':>10}  {'core (ms)':>9}  {'x RT':>6}  {'run() (ms)':>10}  {'x RT':>6}  "
          f"{'libcosim (s)':>12}  {'x RT':>5}  {'nested fmpy (s)':>15}  {'x RT':>5}")
    from fmpy import simulate_fmu

    for seat in KINDS:
        sim = Simulation(Occupant("M50", "relaxed").model("seated", seat=seat))
        n = int(round(duration / sim.dt))
        t = np.arange(n + 1) * sim.dt
        ain = np.zeros((n + 1, 2))
        ain[:, 0] = p.az(t)
        sim.advance(ain[:3])

        def core():
            sim.reset()
            assert sim.advance(ain) == 0

        t_core = best(core, a.repeat)
        run(p, seat=seat)
        t_run = best(lambda: run(p, seat=seat), max(2, a.repeat // 3))
        cosim(p, seat, fmu_dir=fmus, duration=0.01)  # warm
        t0 = time.perf_counter()
        c = cosim(p, seat, fmu_dir=fmus)
        t_cos = time.perf_counter() - t0
        h = 1e-3
        tt = np.arange(0.0, duration + h / 2, h)
        sig = np.zeros(len(tt), dtype=[("time", float), ("floor.az", float), ("floor.ax", float)])
        sig["time"] = tt
        sig["floor.az"] = p.az(tt)
        t0 = time.perf_counter()
        simulate_fmu(f"{fmus}/LumbarSpine{seat.capitalize()}.fmu", stop_time=duration, output_interval=h,
                     input=sig, output=["T12L1.Fz"])
        t_nest = time.perf_counter() - t0
        print(f"{seat:>10}  {t_core * 1e3:9.2f}  {duration / t_core:6.0f}  {t_run * 1e3:10.1f}  "
              f"{duration / t_run:6.1f}  {t_cos:12.2f}  {duration / t_cos:5.2f}  {t_nest:15.2f}  "
              f"{duration / t_nest:5.2f}")
        del c
    print(f"libcosim: communication step {COSIM_STEP * 1e6:.0f} us, wall time including FMU "
          "instantiation and initialisation; nested FMU: fmpy, 1 ms host step (the container steps "
          f"its FMUs every {COSIM_STEP * 1e6:.0f} us), including instantiation")


if __name__ == "__main__":
    main()
