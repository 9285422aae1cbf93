"""Rewrite tests/golden/results.json from the current code (a deliberate act: say why in the commit).

    python tests/golden/regenerate.py [--only NAME ...]
"""
from __future__ import annotations

import argparse
import datetime
import json
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from cases import CASES, compute  # noqa: E402

RESULTS = HERE / "results.json"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--only", nargs="*", default=None, help="regenerate only these cases")
    a = ap.parse_args()
    old = json.loads(RESULTS.read_text()) if RESULTS.is_file() else {"cases": {}}
    names = a.only or list(CASES)
    fmu = None
    if any(CASES[n][0] == "fmu" for n in names):
        from lumbar_fmu import build_lumbar_spine

        fmu = build_lumbar_spine(tempfile.mkdtemp(prefix="golden_fmu_"))
    commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                            cwd=HERE).stdout.strip()
    dirty = bool(subprocess.run(["git", "status", "--porcelain", "--", "lumbar_fmu", "seats"],
                                capture_output=True, text=True, cwd=HERE.parents[1]).stdout.strip())
    today = datetime.date.today().isoformat()
    cases = dict(old["cases"])
    for n in names:
        kind, args = CASES[n]
        print(f"{n} ...", flush=True)
        cases[n] = {"kind": kind, "args": json.loads(json.dumps(args, default=str)),
                    "command": f"python tests/golden/regenerate.py --only {n}",
                    "commit": commit + ("+changes" if dirty else ""), "date": today,
                    "values": compute(n, fmu)}
    RESULTS.write_text(json.dumps({"about": __doc__.strip().splitlines()[0], "cases": cases},
                                  indent=1, sort_keys=True) + "\n")
    print(f"wrote {RESULTS} ({len(names)} cases)")


if __name__ == "__main__":
    main()
