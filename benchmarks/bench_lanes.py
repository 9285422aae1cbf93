"""Cases side by side: microseconds per case-step of the lane kernels against one case at a time.

Run: python benchmarks/bench_lanes.py [--cases N] [--repeat R] [--json]
For three models (the seated M50 with musculature and IAP, the same without them, the potted spine
of the sensitivity study), on one core: the single-case integrator's us per step, then the lane
kernels' us per case-step for N cases of the model (a multiple of LANES fills every block), and the
ratio. ``--widths``: also the per-case-step cost of a block at every number of cases from 1 to
LANES (a partial block costs a full one): what ``studies.batch.MIN_BLOCK`` is chosen from. On a tree
without the lane kernels (``before_after.py --before``) only the single-case figures are printed.
"""
from __future__ import annotations

import argparse
import json

from bench_core import best
from lumbar_fmu.studies.batch import _inputs, _simulation, _split

try:
    from lumbar_fmu.solve.lanes import LANES, advance_many
except ImportError:  # an earlier tree
    LANES, advance_many = None, None

MODELS = (("seated full", {"experiment": "seated", "pulse": "halfsine:10g:100ms"}),
          ("seated bare", {"experiment": "seated", "muscles": False, "iap": False, "activation": "none",
                           "pulse": "halfsine:10g:100ms"}),
          ("potted full", {"experiment": "subfailure"}))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=64)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--widths", action="store_true", help="the cost of a block at 1 ... LANES cases")
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    a = ap.parse_args()
    figures: dict = {}
    for label, case in MODELS:
        c, seat, variables = _split(case)
        sim = _simulation(c, seat, variables)
        ain, _ = _inputs(c, sim)
        n = ain.shape[0] - 1

        def alone():
            sim.reset()
            assert sim.advance(ain) == 0

        alone()
        single = best(alone, a.repeat) / n * 1e6
        figures[f"{label} single us/step"] = single
        if advance_many is None:
            continue
        advance_many([sim] * LANES, [ain] * LANES)  # compiled / loaded from cache
        side = best(lambda: advance_many([sim] * a.cases, [ain] * a.cases), a.repeat) / n / a.cases * 1e6
        figures[f"{label} lanes us/case-step"] = side
        figures[f"{label} speed-up x"] = single / side
        if a.widths:
            for b in range(1, LANES + 1):
                figures[f"{label} block of {b} us/case-step"] = (
                    best(lambda: advance_many([sim] * b, [ain] * b), a.repeat) / n / b * 1e6)
    if a.json:
        print(json.dumps(figures))
        return
    print(f"one core, best of {a.repeat}; {a.cases} cases side by side in blocks of {LANES}")
    for k, v in figures.items():
        print(f"{k:>44}: {v:8.3f}")
    print("target: full model at most 0.35 us per case-step at the best block")


if __name__ == "__main__":
    main()
