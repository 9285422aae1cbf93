"""The README's main job: build LumbarSpine.fmu, run it in fmpy on a standard pulse, print the joint
loads and risk, and save a plot."""
from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..analysis.plotting import plot_loads_and_risk
from ..analysis.summary import history_peaks, injury_block, joint_block, json_text
from ..experiments.pulses import DEFAULT_PULSE, parse_pulse
from ..parameters.anatomy import JOINT_NAMES
from .build import build_lumbar_spine
from .fmpy_run import simulate_pulse

SUBJECT = "M50"


def demo(out_dir: "str | Path" = "lumbar_fmu_demo", pulse: str = DEFAULT_PULSE,
         progress: Callable[[str], None] | None = None) -> dict:
    """Build the FMU into ``out_dir``, run it in fmpy on ``pulse``, save ``demo.png`` and
    ``demo.json`` there; returns the summary (what ``demo.json`` holds). ``progress(message)`` is
    told of each step of the build (the first one compiles the model: about a minute)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    fmu = build_lumbar_spine(out, progress=progress)
    t_build = time.perf_counter() - t0
    p = parse_pulse(pulse)
    t0 = time.perf_counter()
    res = simulate_pulse(fmu, p, SUBJECT)
    t_sim = time.perf_counter() - t0
    hist = {k: np.column_stack([res[f"{n}.{k}"] for n in JOINT_NAMES]) for k in ("Fz", "Fx", "My")}
    summary = {
        "fmu": str(fmu), "pulse": p.describe(), "subject": SUBJECT, "activation": "relaxed",
        "peak": joint_block(history_peaks(res["time"], hist["Fz"], hist["Fx"], hist["My"])),
        **injury_block(SUBJECT, float(res["T12L1.Fz_peak"][-1]), float(res["lumbar_load_peak"][-1]),
                       float(res["DRIz"][-1])),
        "valid": bool(res["valid"][-1]),
        "build_s": t_build, "fmpy_wall_s": t_sim,
    }
    peak = summary["risk"]["T12L1_Fz_peak"]
    plot = plot_loads_and_risk(res["time"], hist["Fz"], SUBJECT, peak,
                               f"LumbarSpine.fmu in fmpy, {SUBJECT}, {p.name}: T12/L1 peak "
                               f"{peak:.0f} N, DRIz {summary['DRIz']:.1f}",
                               out / "demo.png", input_trace=p.az(res["time"]))
    summary["plot"] = str(plot)
    summary["json"] = str(out / "demo.json")
    (out / "demo.json").write_text(json_text(summary), encoding="utf-8")
    return summary
