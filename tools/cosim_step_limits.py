"""Measure each seat's co-simulation error against the monolithic solve over communication steps.

Prints, per seat and step, the largest relative error of the T12/L1 peak force of the libcosim
run (seat FMU + LumbarSpine.fmu, explicit coupling) against ``run`` (the same seat inside one
integrator) over three floor pulses: FAA 14 CFR 27.562 and 25.562 and a 12 g / 50 ms half-sine.
``fmi.structure.MAX_COSIM_STEP`` is the longest step each seat keeps within 1 %: this script is
where those numbers come from.

    python tools/cosim_step_limits.py [fmu_dir]
"""
from __future__ import annotations

import math
import sys
import tempfile

from lumbar_fmu import build_all, run
from lumbar_fmu.errors import LumbarFmuError
from lumbar_fmu.fmi.cosim import cosim

PULSES = ("faa-27.562-b1", "faa-25.562-b1", "halfsine:12g:50ms")
STEPS = (1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3)
SEATS = ("rigid", "cushion", "stroking", "suspension")


def main(fmu_dir: str) -> None:
    print(f"{'seat':<11}" + "".join(f"{s * 1e3:>10.1f} ms" for s in STEPS))
    for seat in SEATS:
        refs = [run(p, seat=seat).to_json()["peak"]["T12L1"]["Fz"] for p in PULSES]
        cells = []
        for step in STEPS:
            worst = 0.0
            try:
                for pulse, ref in zip(PULSES, refs):
                    got = cosim(pulse, seat, step=step, fmu_dir=fmu_dir, check_step=False).to_json()
                    err = got["peak"]["T12L1"]["Fz"] / ref - 1.0
                    worst = err if abs(err) > abs(worst) or not math.isfinite(err) else worst
                cells.append(f"{worst * 100:+12.2f}%" if math.isfinite(worst) else f"{'diverged':>13}")
            except LumbarFmuError as exc:
                cells.append(f"{'failed':>13}")
                print(f"  {seat} at {step:g} s: {exc}", file=sys.stderr)
        print(f"{seat:<11}" + "".join(cells), flush=True)


if __name__ == "__main__":
    if len(sys.argv) > 1:
        main(sys.argv[1])
    else:
        with tempfile.TemporaryDirectory() as d:
            build_all(d)
            main(d)
