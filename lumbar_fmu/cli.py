"""Command line: ``lumbar-fmu`` (see ``shared/spec/fmu-interface.md`` for the contract)."""
from __future__ import annotations

import argparse
import json
import sys

from . import __version__
from . import constants as C
from .subjects import SUBJECT_NAMES


def _table(rows: list[list[str]], header: list[str]) -> str:
    widths = [max(len(str(r[i])) for r in rows + [header]) for i in range(len(header))]
    line = "  ".join(h.rjust(w) for h, w in zip(header, widths))
    out = [line, "-" * len(line)]
    out += ["  ".join(str(c).rjust(w) for c, w in zip(r, widths)) for r in rows]
    return "\n".join(out)


def print_loads(peak: dict, risk: float, subject: str, extra: list[str]) -> None:
    rows = [[j, f"{v['Fz']:.0f}", f"{v['t_Fz'] * 1e3:.1f}", f"{v['Fx']:.0f}", f"{v['My']:.1f}"]
            for j, v in peak.items()]
    print(_table(rows, ["joint", "Fz peak (N)", "t (ms)", "Fx peak (N)", "My peak (N m)"]))
    print(f"T12/L1 fracture risk ({subject}): {risk:.1%} at {peak['T12L1']['Fz']:.0f} N")
    for line in extra:
        print(line)


def parse_activation(a) -> object:
    """The --activation state, or the custom values of --act GROUP=VALUE,..."""
    if a.act is None:
        return a.activation
    from .layout import GROUPS

    vals = {}
    for item in a.act.split(","):
        if "=" not in item:
            raise ValueError(f"--act {a.act!r}: expected GROUP=VALUE pairs separated by commas, "
                             f"groups {', '.join(GROUPS)}")
        k, v = item.split("=", 1)
        try:
            vals[k.strip().upper()] = float(v)
        except ValueError:
            raise ValueError(f"--act: {v!r} is not a number") from None
    return vals


def parse_seat_params(text: str | None) -> dict:
    """--seat-param NAME=VALUE,... as a dict (validated by the seat)."""
    if not text:
        return {}
    out = {}
    for item in text.split(","):
        if "=" not in item:
            raise ValueError(f"--seat-param {text!r}: expected NAME=VALUE pairs separated by commas "
                             "(lumbar-fmu seats lists the names)")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def seat_line(j: dict) -> list[str]:
    s = j["seat"]
    if s["name"] == "rigid":
        return []
    line = (f"seat {s['name']}: pan acceleration peak {s['pan_az_peak_mps2'] / C.GRAVITY:.1f} g, "
            f"largest compression {s['max_compression_m'] * 1e2:.1f} cm, element force peak "
            f"{s['peak_seat_force_N']:.0f} N")
    if s["name"] == "stroking":
        line += f", stroke used {s['stroke_used_m'] * 1e2:.1f} cm, {s['energy_absorbed_J']:.0f} J absorbed"
    if s.get("bottomed"):
        line += " (bottomed out / end stop)"
    return [line]


def cmd_run(a) -> int:
    from .simulate import run

    r = run(a.pulse, subject=a.subject, activation=parse_activation(a), muscles=a.muscles, iap=a.iap,
            seat=a.seat, seat_params=parse_seat_params(a.seat_param), duration=a.duration, dt=a.dt,
            units=a.units, accelerometer_input=a.accelerometer_input)
    if a.plot:
        r.plot(a.plot)
    j = r.to_json()
    if a.json:
        print(json.dumps(j, indent=2))
    else:
        faa = j["faa_25_562_lumbar"]
        where = "seat-pan" if a.seat == "rigid" else f"floor, {a.seat} seat,"
        print(f"{r.subject}, activation {r.activation}, {where} pulse {r.pulse.name} "
              f"({r.pulse.peak_az / C.GRAVITY:.1f} g, {r.pulse.duration * 1e3:.0f} ms), "
              f"{j['duration_s'] * 1e3:.0f} ms at dt {r.dt * 1e6:.0f} us")
        print_loads(j["peak"], r.risk_t12l1, r.subject, [
            f"DRIz: {r.driz:.2f} (about 5 % risk at {C.DRI_5PCT:g}; AEP-55 limit {C.DRI_AEP55_LIMIT:g})",
            f"lumbar load peak (L5/S1): {r.lumbar_load_peak:.0f} N, 14 CFR 25.562 limit "
            f"{C.FAA_LUMBAR_LIMIT:.0f} N: {'pass' if faa['pass'] else 'FAIL'}",
            *([f"intra-abdominal pressure: {j['iap']['static_Pa']:.0f} Pa at rest, peak "
               f"{j['iap']['peak_Pa']:.0f} Pa"] if a.iap else []),
            *(["muscle tension peaks (N): " + ", ".join(f"{g} {v['peak_N']:.0f}"
                                                           for g, v in j["muscles"].items())]
              if a.muscles else []),
            *seat_line(j),
            *[f"warning: {w}" for w in j["warnings"]],
            *([f"plot: {a.plot}"] if a.plot else []),
        ])
    return 0


def cmd_cosim(a) -> int:
    from .cosim import cosim

    r = cosim(a.pulse, a.seat, a.subject, a.activation, step=a.step, duration=a.duration,
              fmu_dir=a.fmu_dir, seat_params={k: float(v) for k, v in parse_seat_params(a.seat_param).items()})
    j = r.to_json()
    if a.json:
        print(json.dumps(j, indent=2))
    else:
        c = j["cosim"]
        print(f"libcosim: Seat{a.seat.capitalize()}.fmu + LumbarSpine.fmu, {r.subject}, {r.activation}, "
              f"floor pulse {r.pulse.name}; {c['steps']} steps of {c['step_s'] * 1e6:.0f} us in "
              f"{c['wall_s']:.2f} s ({c['realtime_factor']:.2f}x real time)")
        print_loads(j["peak"], j["risk"]["T12L1"], r.subject, [
            f"DRIz: {j['DRIz']:.2f}", f"lumbar load peak (L5/S1): {j['lumbar_load_peak']:.0f} N",
            *seat_line({"seat": {**j["seat"], "bottomed": False}})])
    return 0


def cmd_compare_seats(a) -> int:
    from .compare import compare_seats

    c = compare_seats(a.pulse, a.subject, a.activation, seats=tuple(a.seats.split(",")))
    plot = c.plot(a.plot) if a.plot else None
    j = c.to_json()
    if plot:
        j["plot"] = str(plot)
    if a.json:
        print(json.dumps(j, indent=2))
        return 0
    print(f"{c.subject}, {c.activation}, floor pulse {c.pulse} ({j['pulse']['description']})")
    rows = [[r["seat"], f"{r['T12L1_Fz_peak_N']:.0f}", f"{r['risk_T12L1']:.1%}", f"{r['DRIz']:.1f}",
             f"{r['lumbar_load_peak_N']:.0f}", "pass" if r["faa_25_562_pass"] else "FAIL",
             f"{r['stroke_used_m'] * 100:.1f}", f"{r['max_seat_compression_m'] * 100:.1f}",
             "yes" if r["bottomed"] else "no"] for r in j["seats"]]
    print(_table(rows, ["seat", "T12L1 peak (N)", "risk", "DRIz", "L5S1 peak (N)", "25.562",
                        "stroke (cm)", "compression (cm)", "bottomed"]))
    if plot:
        print(f"plot: {plot}")
    return 0


def _scheduler(a):
    return "serial" if a.serial else a.scheduler


def cmd_sensitivity(a) -> int:
    from .sensitivity import sensitivity

    r = sensitivity(a.cases, a.seed, experiment=a.experiment, out=a.out, scheduler=_scheduler(a),
                    workers=a.workers, subject=a.subject, activation=a.activation, pulse=a.pulse,
                    plots=not a.no_plots, progress=not a.json, chunk=a.chunk)
    j = r.to_json()
    if a.json:
        print(json.dumps(j, indent=2, default=float))
        return 0
    run = j["run"]
    print(f"sensitivity: {j['cases']} LHS cases (seed {a.seed}) of the {a.experiment} experiment, "
          f"{run['cases_run']} run now ({run['cases_resumed']} found done) in {run['wall_s']:.1f} s on "
          f"{run['workers']} worker(s); results in {a.out}")
    for key in ("T12L1.Fz_peak", "L5S1.Fz_peak", "iap_peak"):
        top = sorted(((abs(d[key]["r"]), name, d[key]) for name, d in j["correlations"].items()
                      if d[key]["r"] == d[key]["r"]), key=lambda x: x[0], reverse=True)[:5]
        print(f"{key} (metamodel R2 {j['metamodel'][key]['r2']:.3f}): " + ", ".join(
            f"{name} r={d['r']:+.2f} [{d['ci'][0]:+.2f}, {d['ci'][1]:+.2f}]" for _, name, d in top))
    for key, f in j["findings"].items():
        print(f"study finding ({f['study']}): {'reproduced' if f['reproduced'] else 'not reproduced'}; "
              f"leading here {', '.join(f['leading_variables'])}")
    return 0


def cmd_sweep(a) -> int:
    from .sweep import sweep

    table, info = sweep(a.spec, a.out, scheduler=_scheduler(a), workers=a.workers,
                        plots=not a.no_plots, progress=not a.json, chunk=a.chunk)
    if a.json:
        print(json.dumps({"cases": info["cases"], "run": info, "out": a.out,
                          "results": str(__import__("pathlib").Path(a.out) / "results.parquet")},
                         indent=2, default=str))
        return 0
    print(f"sweep: {info['cases']} cases, {info['cases_run']} run now ({info['cases_resumed']} found done) in "
          f"{info['wall_s']:.1f} s on {info['workers']} worker(s): {a.out}/results.parquet")
    if info.get("plot"):
        print(f"plot: {info['plot']}")
    return 0


def cmd_weibayes(a) -> int:
    from .weibayes import analysis

    j = analysis()
    if a.json:
        print(json.dumps(j, indent=2))
        return 0
    inc = j["incidence"]
    print(f"convulsive therapy, thoracic/thoracolumbar fractures: men {inc['male']['fractured']}/"
          f"{inc['male']['n']}, women {inc['female']['fractured']}/{inc['female']['n']} "
          f"(lumbar fractures {inc['all']['lumbar_fractures']})")
    rows = [[k, f"{c['shape']:.3f}", f"{c['scale_N']:.0f}", f"{c['ci95_N'][0]:.0f}-{c['ci95_N'][1]:.0f}",
             f"{c['tetanic_T12L1_N']:.0f}", f"{c['seed_scale_N']:.0f}", f"{c['difference_pct']:+.1f} %"]
            for k, c in j["curves"].items()]
    print(_table(rows, ["curve", "shape", "scale (N)", "95 % CI", "tetanic F (N)", "seed (N)", "difference"]))
    print(j["method"])
    return 0


def cmd_seats(a) -> int:
    from seats.parameters import KINDS, describe

    items = {k: describe(k) for k in KINDS}
    if a.json:
        print(json.dumps({"seats": items}, indent=2))
        return 0
    for k, params in items.items():
        print(f"{k}:")
        for p in params:
            print(f"  {p['name']:24s} {p['value']:<10g} {p['unit']:6s} [{p['low']:g}, {p['high']:g}]  "
                  f"{p['source']}")
    return 0


def cmd_experiment(a) -> int:
    from .experiments import sacral_displacement

    r = sacral_displacement(a.case, peak_mm=a.peak_mm, subject=a.subject, activation=parse_activation(a))
    if a.plot:
        from .plotting import plot_experiment

        plot_experiment(r, a.plot)
    j = r.to_json()
    if a.json:
        print(json.dumps(j, indent=2))
    else:
        print(f"potted spine, {r.subject}, case {r.case}: sacral displacement D = "
              f"{r.peak_displacement * 1e3:.3f} mm (sin^2 pulse, 24 ms)")
        print_loads(j["peak"], r.risk, r.subject,
                    [f"strain energy at the T12/L1 peak: {r.energy_at_peak:.2f} J"]
                    + ([f"seed targets: {j['targets']}"] if j["targets"] else [])
                    + ([f"plot: {a.plot}"] if a.plot else []))
    return 0


def cmd_optimise(a) -> int:
    from .activation import optimise

    r = optimise(a.subject, a.state)
    j = r.to_json()
    if a.json:
        print(json.dumps(j, indent=2))
    else:
        print(f"optimised {r.state} state, {r.subject} (standing, sacrum fixed, gravity, IAP baseline "
              f"{r.baseline_iap:.0f} Pa): {j['message']}, {j['evaluations']} equilibria")
        rows = [[g, f"{v:.4f}", f"{j['muscle_force_N'][g]:.0f}"] for g, v in j["activations"].items()]
        print(_table(rows, ["group", "activation", "tension (N)"]))
        print(f"T12/L1 compression {j['T12L1_compression_N']:.0f} N (limit 5237 N); torso CG AP "
              f"displacement {j['torso_dx_mm']:.2f} mm (limit 3 mm); IAP {j['iap_Pa']:.0f} Pa "
              f"({j['iap_change_Pa']:+.0f} Pa from the baseline)")
    return 0


def cmd_pulses(a) -> int:
    from .pulses import LIBRARY

    items = [p.describe() for p in LIBRARY.values()]
    if a.json:
        print(json.dumps({"pulses": items}, indent=2))
    else:
        rows = [[p["name"], f"{p['peak_az_g']:.1f}", f"{p['duration_s'] * 1e3:.0f}",
                 f"{p['delta_v_mps']:.2f}", p["description"]] for p in items]
        print(_table(rows, ["name", "peak az (g)", "ms", "dv (m/s)", "what it is"]))
        print("\nparametric: halfsine:<g>g:<ms>ms, triangle:<g>g:<rise_ms>ms:<ms>ms; or a CSV "
              "file with a header time,az (s, m/s2; --units g)")
    return 0


def cmd_build(a) -> int:
    from .fmu_build import build_all

    paths = build_all(a.out)
    if a.json:
        print(json.dumps({"fmus": [str(p) for p in paths]}, indent=2))
    else:
        for p in paths:
            print(f"wrote {p}")
    return 0


def cmd_demo(a) -> int:
    from .demo import demo

    return demo(a.out, as_json=a.json)


def _activation_args(p, default="relaxed", none_help="none: no active muscle (passive tissue and IAP remain)"):
    p.add_argument("--activation", default=default,
                   choices=("none", "relaxed", "tensed", "relaxed-study", "tensed-study"),
                   help=f"muscle activation state (default {default}); {none_help}; *-study: the "
                        "seed's M50 states")
    p.add_argument("--act", default=None, metavar="GROUP=A,...",
                   help="custom activations per group in 0-1 (others 0), e.g. LUMULT=0.2,RECTABD=0.1")


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="lumbar-fmu", description="Lumbar spine occupant model for "
                                "vertical impact: joint loads T11/T12-L5/S1 and injury risk.")
    p.add_argument("--version", action="version", version=f"lumbar-fmu {__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    d = sub.add_parser("demo", help="build the FMU, run it in fmpy on a standard pulse, print loads "
                       "and risk, save a plot")
    d.add_argument("--out", default="lumbar_fmu_demo", help="output folder (default lumbar_fmu_demo)")
    d.add_argument("--json", action="store_true")
    d.set_defaults(func=cmd_demo)

    b = sub.add_parser("build", help="write LumbarSpine.fmu, the seat FMUs, their OSP system "
                       "structures and the nested seat-plus-occupant FMUs")
    b.add_argument("--out", default=".", help="output folder (default .)")
    b.add_argument("--json", action="store_true")
    b.set_defaults(func=cmd_build)

    r = sub.add_parser("run", help="run the seated occupant on a seat-pan pulse")
    r.add_argument("--pulse", default="faa-25.562-b1",
                   help="halfsine:<g>g:<ms>ms, triangle:<g>g:<rise_ms>ms:<ms>ms, a named pulse "
                        "(lumbar-fmu pulses) or a CSV file time,az (default faa-25.562-b1)")
    r.add_argument("--subject", default="M50", choices=SUBJECT_NAMES)
    _activation_args(r)
    r.add_argument("--muscles", action=argparse.BooleanOptionalAction, default=True,
                   help="active and passive musculature (default on; --no-muscles: the bare spine)")
    r.add_argument("--iap", action=argparse.BooleanOptionalAction, default=True,
                   help="intra-abdominal pressure (default on)")
    _seat_args(r, "rigid", "seat under the occupant (default rigid: the pulse is the seat-pan "
               "acceleration; otherwise it drives the floor under the seat)")
    r.add_argument("--duration", type=float, default=None,
                   help="run length (s); default the pulse plus 150 ms")
    r.add_argument("--units", default="si", choices=("si", "g"), help="units of a CSV pulse")
    r.add_argument("--dt", type=float, default=None, help="internal step (s); default the model's")
    r.add_argument("--accelerometer-input", action="store_true",
                   help="the pulse includes gravity (+1 g at rest)")
    r.add_argument("--json", action="store_true", help="print one JSON object")
    r.add_argument("--plot", metavar="FILE.png", help="save joint-force histories and the risk curve")
    r.set_defaults(func=cmd_run)

    e = sub.add_parser("experiment", help="the seed study's experiments")
    e.add_argument("name", choices=("sacral-displacement",))
    e.add_argument("--case", default="subfailure", choices=("subfailure", "failure"))
    e.add_argument("--peak-mm", type=float, default=None, help="peak sacral displacement D (mm)")
    e.add_argument("--subject", default="M50", choices=SUBJECT_NAMES)
    _activation_args(e, default="none", none_help="none: the seed's osteoligamentous spine (no torso, "
                     "muscles or IAP); other states add the musculature and the IAP")
    e.add_argument("--json", action="store_true")
    e.add_argument("--plot", metavar="FILE.png")
    e.set_defaults(func=cmd_experiment)

    o = sub.add_parser("optimise-activation", help="optimise the relaxed or tensed muscle activations")
    o.add_argument("--subject", default="M50", choices=SUBJECT_NAMES)
    o.add_argument("--state", default="relaxed", choices=("relaxed", "tensed"))
    o.add_argument("--json", action="store_true")
    o.set_defaults(func=cmd_optimise)

    ps = sub.add_parser("pulses", help="list the named standard pulses")
    ps.add_argument("--json", action="store_true")
    ps.set_defaults(func=cmd_pulses)

    st = sub.add_parser("seats", help="list the seat models' parameters, ranges and sources")
    st.add_argument("--json", action="store_true")
    st.set_defaults(func=cmd_seats)

    from .cosim import DEFAULT_STEP

    cs = sub.add_parser("cosim", help="co-simulate a seat FMU and LumbarSpine.fmu in libcosim")
    cs.add_argument("--pulse", default="faa-25.562-b1", help="floor pulse (as for run)")
    _seat_args(cs, "stroking", "seat FMU (default stroking)")
    cs.add_argument("--subject", default="M50", choices=SUBJECT_NAMES)
    cs.add_argument("--activation", default="relaxed", choices=("none", "relaxed", "tensed"))
    cs.add_argument("--step", type=float, default=DEFAULT_STEP,
                    help=f"communication step (s), default {DEFAULT_STEP:g} (see README: 2 %% agreement)")
    cs.add_argument("--duration", type=float, default=None, help="default the pulse plus 150 ms")
    cs.add_argument("--fmu-dir", default=None,
                    help="folder written by lumbar-fmu build (default: build into a temporary folder)")
    cs.add_argument("--json", action="store_true")
    cs.set_defaults(func=cmd_cosim)

    cp = sub.add_parser("compare-seats", help="table and plot of load, risk, DRIz and stroke per seat")
    cp.add_argument("--pulse", default="faa-27.562-b1", help="floor pulse (as for run)")
    cp.add_argument("--subject", default="M50", choices=SUBJECT_NAMES)
    cp.add_argument("--activation", default="relaxed",
                    choices=("none", "relaxed", "tensed", "relaxed-study", "tensed-study"))
    cp.add_argument("--seats", default="rigid,cushion,stroking,suspension",
                    help="comma-separated seats (default all four)")
    cp.add_argument("--plot", default="compare_seats.png", metavar="FILE.png",
                    help="plot file (default compare_seats.png; '' for none)")
    cp.add_argument("--json", action="store_true")
    cp.set_defaults(func=cmd_compare_seats)

    def _study_args(q):
        q.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="a running Dask scheduler (tcp://host:8786); default a LocalCluster here")
        q.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: cores)")
        q.add_argument("--serial", action="store_true", help="run in this process, without Dask")
        q.add_argument("--chunk", type=int, default=None,
                       help="cases per task and per Parquet part (default 100)")
        q.add_argument("--no-plots", action="store_true")
        q.add_argument("--json", action="store_true")

    se = sub.add_parser("sensitivity", help="the study's Latin-hypercube sensitivity analysis")
    se.add_argument("--cases", type=int, default=44, help="LHS cases (default 44, the study's)")
    se.add_argument("--seed", type=int, default=1)
    se.add_argument("--experiment", default="subfailure", choices=("subfailure", "seated"),
                    help="subfailure: the potted spine, 3 mm, muscles and IAP (the study's); seated: "
                         "the occupant on --pulse")
    se.add_argument("--pulse", default="halfsine:10g:100ms", help="pulse of the seated experiment")
    se.add_argument("--subject", default="M50", choices=SUBJECT_NAMES)
    se.add_argument("--activation", default="relaxed", choices=("relaxed", "tensed", "relaxed-study",
                                                                "tensed-study", "none"))
    se.add_argument("--out", default="sensitivity", help="output folder (Parquet, plots, JSON)")
    _study_args(se)
    se.set_defaults(func=cmd_sensitivity)

    sw = sub.add_parser("sweep", help="population and seat-design sweep from a TOML/YAML spec")
    sw.add_argument("spec", help="the spec file (see examples/crash_seat_sweep.toml)")
    sw.add_argument("--out", default="sweep", help="output folder (Parquet, plot, JSON)")
    _study_args(sw)
    sw.set_defaults(func=cmd_sweep)

    wb = sub.add_parser("weibayes", help="the full-activation Weibayes risk curves (brief section 11)")
    wb.add_argument("--json", action="store_true")
    wb.set_defaults(func=cmd_weibayes)
    return p


def _seat_args(p, default: str, help_text: str) -> None:
    from seats.parameters import KINDS

    p.add_argument("--seat", default=default, choices=KINDS, help=help_text)
    p.add_argument("--seat-param", default=None, metavar="NAME=VALUE,...",
                   help="seat parameters (lumbar-fmu seats lists names, units and ranges)")


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print(f"lumbar-fmu {args.command}: interrupted; finished parts are kept, run the same command "
              "again to go on", file=sys.stderr)
        return 130
    except (ValueError, FileNotFoundError, RuntimeError) as exc:
        print(f"lumbar-fmu {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())


