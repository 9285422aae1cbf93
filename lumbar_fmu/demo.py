"""The README's main job: build LumbarSpine.fmu, run it in fmpy on a standard pulse, print the joint
loads and risk, and save a plot."""
from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from . import constants as C
from .fmu_build import build_lumbar_spine
from .fmu_run import simulate_pulse
from .layout import CONTRACT_JOINTS, JOINT_NAMES
from .plotting import plot_loads_and_risk
from .pulses import DEFAULT_PULSE, parse_pulse

SUBJECT = "M50"


def demo(out_dir="lumbar_fmu_demo", pulse: str = DEFAULT_PULSE, as_json: bool = False) -> int:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    fmu = build_lumbar_spine(out)
    t_build = time.perf_counter() - t0
    p = parse_pulse(pulse)
    t0 = time.perf_counter()
    res = simulate_pulse(fmu, p, SUBJECT)
    t_sim = time.perf_counter() - t0
    peak = {}
    for j in CONTRACT_JOINTS:
        k = int(np.argmax(res[f"{j}.Fz"]))
        peak[j] = {"Fz": float(res[f"{j}.Fz"][k]), "t_Fz": float(res["time"][k]),
                   "Fx": float(res[f"{j}.Fx"][np.argmax(np.abs(res[f"{j}.Fx"]))]),
                   "My": float(res[f"{j}.My"][np.argmax(np.abs(res[f"{j}.My"]))])}
    summary = {
        "fmu": str(fmu), "pulse": p.describe(), "subject": SUBJECT, "activation": "relaxed",
        "peak": peak,
        "risk": {"T12L1": float(res["risk.T12L1"][-1]), "T12L1_Fz_peak": float(res["T12L1.Fz_peak"][-1])},
        "DRIz": float(res["DRIz"][-1]), "lumbar_load_peak": float(res["lumbar_load_peak"][-1]),
        "faa_25_562_lumbar_pass": bool(res["lumbar_load_peak"][-1] <= C.FAA_LUMBAR_LIMIT),
        "valid": bool(res["valid"][-1]),
        "build_s": t_build, "fmpy_wall_s": t_sim,
    }
    fz = np.column_stack([res[f"{n}.Fz"] for n in JOINT_NAMES])
    plot = plot_loads_and_risk(res["time"], fz, SUBJECT, summary["risk"]["T12L1_Fz_peak"],
                               f"LumbarSpine.fmu in fmpy, {SUBJECT}, {p.name}: T12/L1 peak "
                               f"{summary['risk']['T12L1_Fz_peak']:.0f} N, DRIz {summary['DRIz']:.1f}",
                               out / "demo.png", input_trace=p.az(res["time"]))
    summary["plot"] = str(plot)
    (out / "demo.json").write_text(json.dumps(summary, indent=2), encoding="utf-8")
    if as_json:
        print(json.dumps(summary, indent=2))
        return 0
    from .cli import print_loads

    print(f"built {fmu} ({t_build:.1f} s); ran it in fmpy on {p.name} ({p.description}; "
          f"{p.source}) in {t_sim:.2f} s")
    print_loads(peak, summary["risk"]["T12L1"], SUBJECT, [
        f"DRIz: {summary['DRIz']:.2f}",
        f"lumbar load peak (L5/S1): {summary['lumbar_load_peak']:.0f} N, 14 CFR 25.562 limit "
        f"{C.FAA_LUMBAR_LIMIT:.0f} N: {'pass' if summary['faa_25_562_lumbar_pass'] else 'FAIL'}",
        f"plot: {plot}", f"summary: {out / 'demo.json'}"])
    return 0
