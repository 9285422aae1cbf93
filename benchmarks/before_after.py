"""Before and after in one run: a benchmark on an earlier revision and on this tree, in turn, and
the ratio of each figure.

Run: python benchmarks/before_after.py --before REV [--rounds N] BENCH [BENCH ARGS ...]
e.g. python benchmarks/before_after.py --before HEAD~3 bench_studies.py --cases 8000

REV is checked out in a temporary git worktree; this tree's BENCH script runs with either package
on its PYTHONPATH (``--json``, so BENCH must take it), the two in turn ``--rounds`` times (default
2), and each figure's best is kept (the lowest for times, the highest for rates). Prints the
figures before, after and their ratio after / before. The worktree is removed at the end.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def figures(tree: Path, bench: list[str]) -> dict:
    env = {**os.environ, "PYTHONPATH": str(tree), "MPLBACKEND": "Agg"}
    p = subprocess.run([sys.executable, str(REPO / "benchmarks" / bench[0]), *bench[1:], "--json"],
                       cwd=tree, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{bench[0]} failed on {tree}:\n{p.stderr[-2000:]}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def better(name: str, a: float, b: float) -> float:
    lower = any(u in name for u in ("us/", " ms", "ms,", "%"))  # times and overheads: lower is better
    return min(a, b) if lower else max(a, b)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--before", required=True, help="the earlier revision (any git revision)")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("bench", nargs=argparse.REMAINDER, help="the benchmark script and its arguments")
    a = ap.parse_args()
    if not a.bench:
        ap.error("name a benchmark script, e.g. bench_core.py")
    old = Path(tempfile.mkdtemp(prefix="bench_before_")) / "tree"
    subprocess.run(["git", "worktree", "add", "--detach", str(old), a.before], cwd=REPO, check=True,
                   capture_output=True)
    try:
        best: dict[str, dict] = {"before": {}, "after": {}}
        for r in range(a.rounds):
            for label, tree in (("before", old), ("after", REPO)):
                print(f"round {r + 1}/{a.rounds}: {label} ...", file=sys.stderr, flush=True)
                for k, v in figures(tree, a.bench).items():
                    best[label][k] = v if k not in best[label] else better(k, best[label][k], v)
    finally:
        subprocess.run(["git", "worktree", "remove", "--force", str(old)], cwd=REPO, capture_output=True)
    print(f"{' '.join(a.bench)}: before = {a.before}, after = this tree, best of {a.rounds} rounds each")
    width = max(len(k) for k in best["after"])
    print(f"{'figure':<{width}}  {'before':>10}  {'after':>10}  {'after/before':>12}")
    for k, v in best["after"].items():
        b = best["before"].get(k)
        ratio = f"{v / b:12.3f}" if b else f"{'-':>12}"
        print(f"{k:<{width}}  {b if b is not None else float('nan'):10.3f}  {v:10.3f}  {ratio}")


if __name__ == "__main__":
    main()
