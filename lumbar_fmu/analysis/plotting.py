"""Plots: joint-force histories beside the T12/L1 risk curve with the run's point on it."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..kernels.layout import OUT_FZ, OUT_PAN_AZ
from ..parameters import constants as C
from ..parameters.anatomy import CONTRACT_JOINTS, JOINT_NAMES
from .load_paths import PATHS, load_path_plot_file, path_histories, total_history
from .risk import t12l1_risk


def _figure():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: object, path: "str | Path", dpi: int = 120) -> Path:
    import matplotlib.pyplot as plt

    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def plot_loads_and_risk(time: np.ndarray, fz: np.ndarray, subject: str, peak: float, title: str,
                        path: "str | Path", extra_lines: list | None = None,
                        input_trace: "np.ndarray | list | None" = None,
                        input_labels: tuple = ("seat-pan acceleration",)) -> Path:
    """Axial force histories per joint (left) and the subject's T12/L1 Weibull curve (right); the
    input(s) ``input_trace`` (one history or a list) on a second axis, named by ``input_labels``."""
    plt = _figure()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.8), gridspec_kw={"width_ratios": [1.6, 1]})
    cmap = plt.get_cmap("viridis")
    for k, name in enumerate(CONTRACT_JOINTS):
        j = JOINT_NAMES.index(name)
        ax1.plot(np.asarray(time) * 1e3, fz[:, j], color=cmap(k / 6), lw=1.4, label=name)
    ax1.set_xlabel("time (ms)")
    ax1.set_ylabel("axial compression Fz (N)")
    ax1.grid(alpha=0.3)
    ax1.legend(ncol=2, fontsize=8, loc="upper right")
    if input_trace is not None:
        axr = ax1.twinx()
        for trace, label, style in zip(input_trace if isinstance(input_trace, list) else [input_trace],
                                       input_labels, ("--", ":")):
            axr.plot(np.asarray(time) * 1e3, np.asarray(trace) / C.GRAVITY, color="0.5", lw=1, ls=style,
                     label=label)
        axr.set_ylabel(" / ".join(input_labels) + " (g)", color="0.4")
        if len(input_labels) > 1:
            axr.legend(fontsize=8, loc="lower right")
    for y, lab in extra_lines or []:
        ax1.axhline(y, color="crimson", ls=":", lw=1)
        ax1.text(ax1.get_xlim()[0], y, f" {lab}", color="crimson", va="bottom", fontsize=8)
    ax1.set_title(title, fontsize=10)
    f = np.linspace(0, 12000, 400)
    ax2.plot(f, t12l1_risk(f, subject), color="k", lw=1.6, label=f"T12/L1 Weibull, {subject}")
    p = float(t12l1_risk(peak, subject))
    ax2.plot([peak], [p], "o", color="crimson", ms=8, label=f"this run: {peak:.0f} N, {p:.1%}")
    ax2.axhline(0.5, color="0.7", lw=0.8)
    ax2.set_xlabel("peak T12/L1 compression (N)")
    ax2.set_ylabel("fracture probability")
    ax2.set_ylim(0, 1)
    ax2.grid(alpha=0.3)
    ax2.legend(fontsize=8, loc="lower right")
    return _save(fig, path, 120)


def plot_run(result: object, path: "str | Path") -> Path:
    """Plot a seated ``RunResult``."""
    fz = result.rec[:, OUT_FZ:OUT_FZ + 7]
    where = "seat pan" if result.seat == "rigid" else f"floor under the {result.seat} seat"
    title = (f"{result.subject}, {result.pulse.name} on the {where}: T12/L1 peak {result.t12l1_peak:.0f} N, "
             f"DRIz {result.driz:.1f}")
    lines = [(C.FAA_LUMBAR_LIMIT, "14 CFR 25.562 lumbar limit 6672 N")]
    if result.seat == "rigid":
        traces, labels = result.az, ("seat-pan acceleration",)
    else:  # the pulse drives the floor; the seat's pan moves as its element lets it
        traces, labels = [result.az, result.rec[:, OUT_PAN_AZ]], ("floor acceleration", "seat-pan acceleration")
    return plot_loads_and_risk(result.time, fz, result.subject, result.t12l1_peak, title, path,
                               lines if result.lumbar_load_peak > 0.5 * C.FAA_LUMBAR_LIMIT else None,
                               input_trace=traces, input_labels=labels)


def plot_cosim(result: object, path: "str | Path") -> Path:
    """Plot a co-simulation's ``CosimResult``: the joint forces at the communication points, the
    floor and seat-pan accelerations, and the T12/L1 risk curve."""
    fz = np.column_stack([result.occupant[f"{j}.Fz"] for j in JOINT_NAMES])
    peak = float(result.occupant["T12L1.Fz_peak"][-1])
    title = (f"{result.subject} on {result.seat_fmu or result.seat} (libcosim, {result.system.upper()}, step "
             f"{result.step * 1e6:.0f} us), {result.pulse.name}: T12/L1 peak {peak:.0f} N")
    return plot_loads_and_risk(result.time, fz, result.subject, peak, title, path,
                               input_trace=[result.floor_az, result.seat_out["seat.az"]],
                               input_labels=("floor acceleration", "seat-pan acceleration"))


#: plot colours of the load paths
_PATH_COLOURS = {"joint": "#3b528b", "muscles": "#c0392b", "tissue": "#e6a23c", "iap": "#21918c",
                 "abdomen": "#8e7cc3"}


def plot_load_paths(time: np.ndarray, rec: np.ndarray, path: "str | Path", levels: tuple[str, ...] = ("T12L1", "L5S1"),
                    title: str = "") -> Path:
    """Stacked histories of the paths at ``levels`` (one panel each): carrying paths stacked above
    zero, pulling paths below, and the total as a line."""
    plt = _figure()
    fig, axes = plt.subplots(1, len(levels), figsize=(6.2 * len(levels), 4.6), squeeze=False)
    t = np.asarray(time) * 1e3
    hist = path_histories(rec)
    for ax, name in zip(axes[0], levels):
        j = JOINT_NAMES.index(name)
        pos = [np.clip(hist[p][:, j], 0.0, None) for p in PATHS]
        neg = [np.clip(hist[p][:, j], None, 0.0) for p in PATHS]
        colours = [_PATH_COLOURS[p] for p in PATHS]
        ax.stackplot(t, pos, colors=colours, labels=PATHS, alpha=0.85)
        ax.stackplot(t, neg, colors=colours, alpha=0.45)
        ax.plot(t, total_history(rec)[:, j], color="k", lw=1.4, label="total across the cut")
        ax.axhline(0.0, color="0.3", lw=0.6)
        ax.set_title(f"{name}: axial load by path (pulling paths below 0)", fontsize=10)
        ax.set_xlabel("time (ms)")
        ax.set_ylabel("axial force across the cut, compression positive (N)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    if title:
        fig.suptitle(title, fontsize=10)
    return _save(fig, path, 120)


def plot_experiment(result: object, path: "str | Path") -> list[Path]:
    """Plot a potted-spine ``ExperimentResult`` to ``path``, and its load paths at T12/L1 and
    L5/S1 beside it (``<stem>_load_paths.png``); returns both files."""
    title = (f"potted spine, {result.subject} {result.activation}, D = {result.peak_displacement * 1e3:.2f} mm: "
             f"T12/L1 peak {result.t12l1_peak:.0f} N, E = {result.energy_at_peak:.1f} J")
    return [plot_loads_and_risk(result.time, result.fz, result.subject, result.t12l1_peak, title, path),
            plot_load_paths(result.time, result.rec, load_path_plot_file(path), title=title)]


def plot_seat_comparison(comp: object, path: "str | Path") -> Path:
    """T12/L1 force and seat-pan acceleration histories per seat (left), and bars of peak T12/L1
    force, risk, DRIz and stroke per seat (right)."""
    plt = _figure()
    fig = plt.figure(figsize=(13, 6.5))
    gs = fig.add_gridspec(2, 3, width_ratios=[1.6, 1, 1])
    ax_f = fig.add_subplot(gs[0, 0])
    ax_a = fig.add_subplot(gs[1, 0], sharex=ax_f)
    colors = plt.get_cmap("tab10")
    j = JOINT_NAMES.index("T12L1")
    for k, (seat, r) in enumerate(comp.results.items()):
        t = np.asarray(r.time) * 1e3
        ax_f.plot(t, r.rec[:, OUT_FZ + j], color=colors(k), lw=1.4, label=seat)
        ax_a.plot(t, r.rec[:, OUT_PAN_AZ] / C.GRAVITY, color=colors(k), lw=1.2, label=seat)
    first = next(iter(comp.results.values()))
    ax_a.plot(np.asarray(first.time) * 1e3, np.asarray(first.az) / C.GRAVITY, color="0.4", lw=1, ls="--",
              label="floor")
    ax_f.set_ylabel("T12/L1 compression (N)")
    ax_f.set_title(f"{comp.subject}, {comp.activation}, floor pulse {comp.pulse}", fontsize=10)
    ax_a.set_ylabel("seat-pan acceleration (g)")
    ax_a.set_xlabel("time (ms)")
    for ax in (ax_f, ax_a):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    rows = comp.rows()
    names = [r["seat"] for r in rows]
    bars = [("T12L1_Fz_peak_N", "peak T12/L1 (N)", 1.0), ("risk_T12L1", "T12/L1 fracture risk (%)", 100.0),
            ("DRIz", "DRIz", 1.0), ("stroke_used_m", "stroke used / seat compression (cm)", 100.0)]
    for i, (key, label, scale) in enumerate(bars):
        ax = fig.add_subplot(gs[i // 2, 1 + i % 2])
        vals = [(r[key] if key != "stroke_used_m" else max(r["stroke_used_m"], r["max_seat_compression_m"]))
                * scale for r in rows]
        ax.bar(names, vals, color=[colors(k) for k in range(len(names))])
        for x, v in enumerate(vals):
            ax.text(x, v, f"{v:.3g}" if abs(v) < 1000 else f"{v:.0f}", ha="center", va="bottom", fontsize=8)
        ax.set_title(label, fontsize=9)
        ax.tick_params(axis="x", labelsize=8, rotation=20)
        ax.grid(alpha=0.3, axis="y")
        if key == "DRIz":
            ax.axhline(C.DRI_5PCT, color="crimson", ls=":", lw=1)
    return _save(fig, path, 120)


def plot_tornado(correlations: dict, response: str, path: "str | Path", title: str = "") -> Path:
    """Tornado plot of the Pearson correlations of ``response`` with each variable, sorted by
    magnitude, with their 95 % confidence intervals."""
    plt = _figure()
    rows = [(name, d[response]["r"], d[response]["ci"]) for name, d in correlations.items()
            if response in d and np.isfinite(d[response]["r"])]
    rows.sort(key=lambda r: abs(r[1]))
    fig, ax = plt.subplots(figsize=(7, 0.28 * len(rows) + 1.4))
    y = np.arange(len(rows))
    r = np.array([row[1] for row in rows])
    lo = np.array([row[2][0] for row in rows])
    hi = np.array([row[2][1] for row in rows])
    ax.barh(y, r, color=np.where(r >= 0, "tab:red", "tab:blue"), alpha=0.8)
    ax.errorbar(r, y, xerr=[r - lo, hi - r], fmt="none", ecolor="k", lw=0.8, capsize=2)
    ax.set_yticks(y, [row[0] for row in rows], fontsize=8)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlim(-1, 1)
    ax.set_xlabel("Pearson correlation coefficient (95 % CI)")
    ax.set_title(f"{response}" + (f" - {title}" if title else ""), fontsize=10)
    ax.grid(alpha=0.3, axis="x")
    return _save(fig, path, 110)


def plot_sweep_risk(table: object, x: str, path: "str | Path", title: str = "") -> Path:
    """T12/L1 fracture risk against pulse severity ``x``: one panel per subject, one line per seat
    (and seat parameters), line style per activation state."""
    plt = _figure()
    subjects = list(dict.fromkeys(table["subject"]))
    fig, axes = plt.subplots(1, len(subjects), figsize=(4.6 * len(subjects), 4), squeeze=False,
                             sharey=True)
    seat_cols = [c for c in table.columns if c.startswith("seat.")]
    styles = ["-", "--", ":", "-."]
    acts = list(dict.fromkeys(table["activation"].astype(str)))
    colors = plt.get_cmap("tab10")
    group_cols = ["seat"] + seat_cols
    for ax, subj in zip(axes[0], subjects):
        sub = table[table["subject"] == subj]
        labels = {}
        for key, grp in sub.groupby(group_cols + ["activation"], dropna=False, sort=False):
            design = key[:-1]
            lab = ", ".join(f"{c.split('.', 1)[-1]}={v:g}" if isinstance(v, float) else str(v)
                            for c, v in zip(group_cols, design) if not (isinstance(v, float) and math.isnan(v)))
            ci = labels.setdefault(lab, len(labels))
            g = grp.sort_values(x)
            ax.plot(g[x], 100 * g["risk_T12L1"], styles[acts.index(str(key[-1])) % 4], marker="o", ms=3,
                    color=colors(ci % 10), label=f"{lab}, {key[-1]}")
        ax.set_title(f"{subj}" + (f" - {title}" if title else ""), fontsize=10)
        ax.set_xlabel(x)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel("T12/L1 fracture risk (%)")
    return _save(fig, path, 110)
