"""Command line: ``lumbar-fmu`` (the commands and their options: docs/cli.md; the JSON keys: docs/getting-started.md).

It only dispatches: each command parses its options, calls one library function, and prints the
result's JSON (``--json``) or its text report (``analysis.report``). Errors of the library print one
line and exit 2; an interrupt exits 130.
"""
from __future__ import annotations

from collections.abc import Callable
import argparse
import sys

from .analysis.summary import json_text
from .errors import InputError, LumbarFmuError
from .parameters.activation_states import STATES, STUDY_STATES
from .parameters.anatomy import GROUPS
from .parameters.subjects import SUBJECT_NAMES
from .version import __version__

ACTIVATIONS = STATES + STUDY_STATES


def _pairs(text: str | None, what: str, hint: str) -> dict[str, str]:
    """NAME=VALUE,... as a dict of strings."""
    if not text:
        return {}
    out = {}
    for item in text.split(","):
        if "=" not in item:
            raise InputError(f"{what} {text!r}: expected NAME=VALUE pairs separated by commas ({hint})")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def activation(a: argparse.Namespace) -> object:
    """The --activation state, or the custom values of --act GROUP=VALUE,..."""
    if a.act is None:
        return a.activation
    vals = {}
    for k, v in _pairs(a.act, "--act", f"groups {', '.join(GROUPS)}").items():
        try:
            vals[k.upper()] = float(v)
        except ValueError:
            raise InputError(f"--act: {v!r} is not a number") from None
    return vals


def seat_params(a: argparse.Namespace) -> dict:
    """--seat-param NAME=VALUE,... (validated by the seat)."""
    return _pairs(a.seat_param, "--seat-param", "lumbar-fmu seats lists the names")


def _emit(a: argparse.Namespace, j: dict, text: Callable[[], str]) -> int:
    print(json_text(j) if a.json else text())
    return 0


def cmd_demo(a: argparse.Namespace) -> int:
    from .analysis import report
    from .fmi.demo import demo

    j = demo(a.out, progress=_progress(a))
    return _emit(a, j, lambda: report.demo(j))


def _progress(a: argparse.Namespace):
    """A build's progress on stderr (none with --json)."""
    return None if a.json else (lambda m: print(f"building {m} ...", file=sys.stderr, flush=True))


def _floats(pairs: dict, what: str) -> dict[str, float]:
    try:
        return {k: float(v) for k, v in pairs.items()}
    except ValueError as exc:
        raise InputError(f"{what}: {exc}") from None


def cmd_build(a: argparse.Namespace) -> int:
    from .fmi.build import build_all, build_seat_fmu_ssp

    if a.ssp_with is None and (a.map or a.seat_param):
        raise InputError("--map and --seat-param go with --ssp-with SEAT.fmu")
    if a.ssp_with is not None:
        paths = [build_seat_fmu_ssp(a.ssp_with, a.out, a.map, a.subject, a.activation,
                                    _floats(seat_params(a), "--seat-param"), progress=_progress(a))]
    else:
        names = None if a.platforms is None else tuple(n.strip() for n in a.platforms.split(","))
        paths = build_all(a.out, progress=_progress(a), backend=a.backend, platforms=names)
    from .analysis import report

    j = {"fmus": [str(p) for p in paths], "files": [{"path": str(p), "what": report.built(p)} for p in paths]}
    return _emit(a, j, lambda: report.build(j))


def cmd_run(a: argparse.Namespace) -> int:
    from .analysis import report
    from .experiments.seated import run

    r = run(a.pulse, subject=a.subject, activation=activation(a), muscles=a.muscles, iap=a.iap,
            seat=a.seat, seat_params=seat_params(a), duration=a.duration, dt=a.dt, units=a.units,
            accelerometer_input=a.accelerometer_input, backrest=a.backrest, posture_control=a.posture_control,
            backrest_params=_floats(_pairs(a.backrest_param, "--backrest-param", "gap, stiffness, damping, "
                                           "friction"), "--backrest-param") or None)
    if a.plot:
        r.plot(a.plot)
    j = r.to_json()
    return _emit(a, j, lambda: report.run(j, a.plot))


def cmd_experiment(a: argparse.Namespace) -> int:
    from .analysis import report
    from .experiments.potted import sacral_displacement

    r = sacral_displacement(a.case, peak_mm=a.peak_mm, subject=a.subject, activation=activation(a))
    if a.plot:
        from .analysis.plotting import plot_experiment

        plot_experiment(r, a.plot)
    j = r.to_json()
    return _emit(a, j, lambda: report.experiment(j, a.plot))


def cmd_optimise(a: argparse.Namespace) -> int:
    from .analysis import report
    from .experiments.activation import optimise

    j = optimise(a.subject, a.state).to_json()
    return _emit(a, j, lambda: report.optimisation(j))


def cmd_pulses(a: argparse.Namespace) -> int:
    from .analysis import report
    from .experiments.pulses import LIBRARY

    items = [p.describe() for p in LIBRARY.values()]
    return _emit(a, {"pulses": items}, lambda: report.pulses(items))


def cmd_seats(a: argparse.Namespace) -> int:
    from seats.parameters import KINDS, describe

    from .analysis import report
    from .model.assembly import design_occupant_mass

    items = {k: describe(k, design_occupant_mass()) for k in KINDS}
    return _emit(a, {"seats": items, "design_occupant_mass_kg": design_occupant_mass()}, lambda: report.seats(items))


def cmd_cosim(a: argparse.Namespace) -> int:
    from .analysis import report
    from .fmi import cosim as co

    if a.ssp and a.seat_fmu:
        raise InputError("--ssp and --seat-fmu: give one (an SSP already holds its seat)")
    if (a.ssp or a.seat_fmu) and a.seat:
        raise InputError("--seat names one of our seat FMUs; with --ssp or --seat-fmu the seat is theirs")
    if a.map and not a.seat_fmu:
        raise InputError("--map renames the ports of a seat FMU: it goes with --seat-fmu")
    if a.floor and not a.ssp:
        raise InputError("--floor names the floor input of an SSP: it goes with --ssp")
    params = _floats(seat_params(a), "--seat-param")
    if a.ssp:
        if params:
            raise InputError("--seat-param: an SSP binds its own parameters (edit its parameter sets)")
        r = co.cosim_ssp(a.ssp, a.pulse, step=a.step, duration=a.duration, subject=a.subject,
                         activation=a.activation, floor=a.floor)
    elif a.seat_fmu:
        r = co.cosim_seat_fmu(a.seat_fmu, a.pulse, a.subject or "M50", a.activation or "relaxed", mapping=a.map,
                              step=a.step or co.COSIM_STEP, duration=a.duration, fmu_dir=a.fmu_dir,
                              seat_params=params, progress=_progress(a))
    else:
        r = co.cosim(a.pulse, a.seat or "stroking", a.subject or "M50", a.activation or "relaxed",
                     step=a.step or co.COSIM_STEP, duration=a.duration, fmu_dir=a.fmu_dir, seat_params=params,
                     progress=_progress(a))
    j = r.to_json()
    if a.plot:
        j["plot"] = str(r.plot(a.plot))
    return _emit(a, j, lambda: report.cosim(j))


def cmd_compare_seats(a: argparse.Namespace) -> int:
    from .analysis import report
    from .experiments.compare import compare_seats

    c = compare_seats(a.pulse, a.subject, a.activation, seats=tuple(a.seats.split(",")))
    j = c.to_json()
    if a.plot:
        j["plot"] = str(c.plot(a.plot))
    return _emit(a, j, lambda: report.compare_seats(j))


def _scheduler(a: argparse.Namespace):
    return "serial" if a.serial else a.scheduler


def cmd_sensitivity(a: argparse.Namespace) -> int:
    from .analysis import report
    from .studies.sensitivity import sensitivity

    r = sensitivity(a.cases, a.seed, experiment=a.experiment, out=a.out, scheduler=_scheduler(a),
                    workers=a.workers, subject=a.subject, activation=a.activation, pulse=a.pulse,
                    plots=not a.no_plots, progress=not a.json, chunk=a.chunk)
    j = r.to_json()
    _emit(a, j, lambda: report.sensitivity(j))
    return _failures(a, j["run"])


def _failures(a: argparse.Namespace, info: dict) -> int:
    """Exit status of a study: 0, or 1 with a summary on stderr when some of its cases failed."""
    if not info.get("failed"):
        return 0
    print(f"lumbar-fmu {a.command}: {info['failed']} of {info['cases']} cases failed (their rows carry the "
          "error; the results are written):", file=sys.stderr)
    for line in info["errors"].values():
        print(f"  {line}", file=sys.stderr)
    return 1


def cmd_sweep(a: argparse.Namespace) -> int:
    from pathlib import Path

    from .analysis import report
    from .studies.sweep import sweep

    _, info = sweep(a.spec, a.out, scheduler=_scheduler(a), workers=a.workers, plots=not a.no_plots,
                    progress=not a.json, chunk=a.chunk)
    j = {"cases": info["cases"], "run": info, "out": a.out, "results": str(Path(a.out) / "results.parquet")}
    _emit(a, j, lambda: report.sweep(info, a.out))
    return _failures(a, info)


def cmd_weibayes(a: argparse.Namespace) -> int:
    from .analysis import report
    from .experiments.weibayes import analysis

    j = analysis()
    return _emit(a, j, lambda: report.weibayes(j))


# -- the parser -------------------------------------------------------------------------------------
PULSE_HELP = ("halfsine:<g>g:<ms>ms, triangle:<g>g:<rise_ms>ms:<ms>ms, slams:<g>g:<ms>ms:<n>x:<period>s "
              "(a train of half-sine slams), a named pulse (lumbar-fmu pulses) or a CSV file time,az[,ax]")


def _activation_args(p: argparse.ArgumentParser, default: str = "relaxed",
                     none_help: str = "none: no active muscle (passive tissue and IAP remain)") -> None:
    p.add_argument("--activation", default=default, choices=ACTIVATIONS,
                   help=f"muscle activation state (default {default}); {none_help}; relaxed-study, tensed-study: the "
                        "study's M50 states")
    p.add_argument("--act", default=None, metavar="GROUP=A,...",
                   help="custom activations per group in 0-1 (others 0), e.g. LUMULT=0.2,RECTABD=0.1")


def _seat_args(p: argparse.ArgumentParser, default: str, help_text: str) -> None:
    from seats.parameters import KINDS

    p.add_argument("--seat", default=default, choices=KINDS, help=help_text)
    p.add_argument("--seat-param", default=None, metavar="NAME=VALUE,...",
                   help="seat parameters (lumbar-fmu seats lists names, units and ranges)")


def _study_args(q: argparse.ArgumentParser) -> None:
    q.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="a running Dask scheduler (tcp://host:8786); default a LocalCluster here")
    q.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: cores)")
    q.add_argument("--serial", action="store_true", help="run in this process, without Dask")
    q.add_argument("--chunk", type=int, default=None, help="cases per task and per Parquet part (default 96)")
    q.add_argument("--no-plots", action="store_true", help="write no plots")
    q.add_argument("--json", action="store_true", help="print one JSON object")


def parser() -> argparse.ArgumentParser:
    """The ``lumbar-fmu`` argument parser."""
    from .fmi.build import PLATFORMS
    from .fmi.structure import COSIM_STEP, MAX_COSIM_STEP
    p = argparse.ArgumentParser(prog="lumbar-fmu", description="Lumbar spine occupant model for vertical impact: "
                                "joint loads T11/T12-L5/S1 and injury risk.")
    p.add_argument("--version", action="version", version=f"lumbar-fmu {__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    d = sub.add_parser("demo", help="build the FMU, run it in fmpy on a standard pulse, print loads "
                       "and risk, save a plot")
    d.add_argument("--out", default="lumbar_fmu_demo", help="output folder (default lumbar_fmu_demo)")
    d.add_argument("--json", action="store_true", help="print one JSON object")
    d.set_defaults(func=cmd_demo)

    b = sub.add_parser("build", help="write LumbarSpine.fmu, the seat FMUs, the seat-plus-occupant FMUs (one "
                       "monolithic solve each), their FMI 3.0 twins, OSP system structures and SSP packages")
    b.add_argument("--out", default=".", help="output folder (default .)")
    b.add_argument("--backend", choices=("native", "pythonfmu"), default="native", help="native (default): C FMI "
                   "layer, the kernels compiled ahead of time; pythonfmu: the FMU embeds the host's Python")
    b.add_argument("--platforms", default=None, metavar="P,...", help=f"native binaries for {', '.join(PLATFORMS)} "
                   "or a comma-separated few of them (default all)")
    b.add_argument("--ssp-with", metavar="SEAT.fmu", default=None,
                   help="write only the SSP package that couples your seat FMU to LumbarSpine.fmu "
                        "(ssp/<seat>LumbarSpine.ssp; LumbarSpine.fmu is built first if --out lacks it)")
    b.add_argument("--map", default=None, metavar="OURS=THEIRS,...",
                   help="with --ssp-with: your seat's port names for seat.az, occupant.Fz, floor.az "
                        "(and seat.z, seat.force to report them)")
    b.add_argument("--subject", default="M50", choices=SUBJECT_NAMES, help="with --ssp-with (default M50)")
    b.add_argument("--activation", default="relaxed", choices=STATES, help="with --ssp-with (default relaxed)")
    b.add_argument("--seat-param", default=None, metavar="NAME=VALUE,...",
                   help="with --ssp-with: your seat FMU's parameters, bound in its parameter set")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.set_defaults(func=cmd_build)

    r = sub.add_parser("run", help="run the seated occupant on a seat-pan pulse")
    r.add_argument("--pulse", default="faa-25.562-b1", help=PULSE_HELP + " (default faa-25.562-b1)")
    r.add_argument("--subject", default="M50", choices=SUBJECT_NAMES)
    _activation_args(r)
    r.add_argument("--muscles", action=argparse.BooleanOptionalAction, default=True,
                   help="active and passive musculature (default on; --no-muscles: the bare spine)")
    r.add_argument("--iap", action=argparse.BooleanOptionalAction, default=True, help="abdominal pressure (default on)")
    _seat_args(r, "rigid", "seat under the occupant (default rigid: the pulse is the seat-pan "
               "acceleration; otherwise it drives the floor under the seat)")
    r.add_argument("--backrest", action=argparse.BooleanOptionalAction, default=True, help="a seat back (default on)")
    r.add_argument("--backrest-param", default=None, metavar="NAME=VALUE,...", help="backrest gap (m, "
                   "0-0.1), stiffness (N/m, 1e4-1e6), damping (N s/m, 0-2e4), friction (0-1)")
    r.add_argument("--posture-control", action=argparse.BooleanOptionalAction, default=None,
                   help="closed-loop postural activation (default: on with the musculature)")
    r.add_argument("--duration", type=float, default=None, help="run length (s, up to 60); default the pulse + 150 ms")
    r.add_argument("--dt", type=float, default=None, help="internal step (s); default the model's")
    r.add_argument("--units", default="si", choices=("si", "g"), help="units of a CSV pulse (default si: m/s2)")
    r.add_argument("--accelerometer-input", action="store_true", help="the pulse includes gravity (+1 g at rest)")
    r.add_argument("--json", action="store_true", help="print one JSON object")
    r.add_argument("--plot", metavar="FILE.png", help="save joint-force histories and the risk curve")
    r.set_defaults(func=cmd_run)

    e = sub.add_parser("experiment", help="the study's experiments")
    e.add_argument("name", choices=("sacral-displacement",))
    e.add_argument("--case", default="subfailure", choices=("subfailure", "failure"))
    e.add_argument("--peak-mm", type=float, default=None, help="peak sacral displacement D (mm)")
    e.add_argument("--subject", default="M50", choices=SUBJECT_NAMES)
    _activation_args(e, default="none", none_help="none: the study's osteoligamentous spine (no torso, "
                     "muscles or IAP); other states add the musculature and the IAP")
    e.add_argument("--json", action="store_true", help="print one JSON object")
    e.add_argument("--plot", metavar="FILE.png", help="save the joint-force histories")
    e.set_defaults(func=cmd_experiment)

    o = sub.add_parser("optimise-activation", help="optimise the relaxed or tensed muscle activations")
    o.add_argument("--subject", default="M50", choices=SUBJECT_NAMES)
    o.add_argument("--state", default="relaxed", choices=("relaxed", "tensed"))
    o.add_argument("--json", action="store_true", help="print one JSON object")
    o.set_defaults(func=cmd_optimise)

    ps = sub.add_parser("pulses", help="list the named standard pulses")
    ps.add_argument("--json", action="store_true", help="print one JSON object")
    ps.set_defaults(func=cmd_pulses)

    st = sub.add_parser("seats", help="list the seat models' parameters, ranges and sources")
    st.add_argument("--json", action="store_true", help="print one JSON object")
    st.set_defaults(func=cmd_seats)

    cs = sub.add_parser("cosim", help="co-simulate a seat FMU and LumbarSpine.fmu in libcosim: one of ours "
                        "(--seat), an SSP package (--ssp) or your own seat FMU (--seat-fmu)")
    cs.add_argument("--pulse", default="faa-25.562-b1", help="floor pulse: " + PULSE_HELP)
    _seat_args(cs, None, "our seat FMU (default stroking)")
    cs.add_argument("--ssp", default=None, metavar="FILE.ssp",
                    help="run an SSP package (ours from lumbar-fmu build, or yours) holding LumbarSpine and a seat")
    cs.add_argument("--floor", default=None, metavar="ELEMENT.CONNECTOR",
                    help="with --ssp: the input the floor pulse drives (m/s2), when the SSP does not say")
    cs.add_argument("--seat-fmu", default=None, metavar="SEAT.fmu",
                    help="your seat FMU: it gives the pan acceleration and takes the occupant's force and the floor "
                         "acceleration (FMI 2.0 co-simulation)")
    cs.add_argument("--map", default=None, metavar="OURS=THEIRS,...",
                    help="with --seat-fmu: your port names, e.g. seat.az=pan_acc,occupant.Fz=load,floor.az=base_acc "
                         "(also seat.z, seat.force to report them); units are checked and converted")
    cs.add_argument("--subject", default=None, choices=SUBJECT_NAMES, help="default M50 (an SSP: its own)")
    cs.add_argument("--activation", default=None, choices=STATES, help="default relaxed (an SSP: its own)")
    cs.add_argument("--step", type=float, default=None,
                    help=f"communication step (s), default {COSIM_STEP:g} (an SSP: its own); refused above our seat's "
                         "measured limit (" + ", ".join(f"{k} {v * 1e3:g} ms" for k, v in MAX_COSIM_STEP.items()) + ")")
    cs.add_argument("--plot", metavar="FILE.png", default=None, help="save the joint forces, accelerations and risk")
    cs.add_argument("--duration", type=float, default=None, help="run length (s); default the pulse plus 150 ms")
    cs.add_argument("--fmu-dir", default=None,
                    help="folder written by lumbar-fmu build (default: build into a temporary folder)")
    cs.add_argument("--json", action="store_true", help="print one JSON object")
    cs.set_defaults(func=cmd_cosim)

    cp = sub.add_parser("compare-seats", help="table and plot of load, risk, DRIz and stroke per seat")
    cp.add_argument("--pulse", default="faa-27.562-b1", help="floor pulse: " + PULSE_HELP)
    cp.add_argument("--subject", default="M50", choices=SUBJECT_NAMES)
    cp.add_argument("--activation", default="relaxed", choices=ACTIVATIONS)
    cp.add_argument("--seats", default="rigid,cushion,stroking,suspension",
                    help="comma-separated seats (default all four)")
    cp.add_argument("--plot", default="compare_seats.png", metavar="FILE.png",
                    help="plot file (default compare_seats.png; '' for none)")
    cp.add_argument("--json", action="store_true", help="print one JSON object")
    cp.set_defaults(func=cmd_compare_seats)

    se = sub.add_parser("sensitivity", help="the study's Latin-hypercube sensitivity analysis")
    se.add_argument("--cases", type=int, default=44, help="LHS cases (default 44, the study's)")
    se.add_argument("--seed", type=int, default=1, help="sampling seed (default 1)")
    se.add_argument("--experiment", default="subfailure", choices=("subfailure", "seated"),
                    help="subfailure: the potted spine, 3 mm, muscles and IAP (the study's); seated: "
                         "the occupant on --pulse")
    se.add_argument("--pulse", default="halfsine:10g:100ms", help="pulse of the seated experiment")
    se.add_argument("--subject", default="M50", choices=SUBJECT_NAMES)
    se.add_argument("--activation", default="relaxed", choices=ACTIVATIONS)
    se.add_argument("--out", default="sensitivity", help="output folder (Parquet, plots, JSON)")
    _study_args(se)
    se.set_defaults(func=cmd_sensitivity)

    sw = sub.add_parser("sweep", help="population and seat-design sweep from a TOML/YAML spec")
    sw.add_argument("spec", help="the spec file (see examples/crash_seat_sweep.toml)")
    sw.add_argument("--out", default="sweep", help="output folder (Parquet, plot, JSON)")
    _study_args(sw)
    sw.set_defaults(func=cmd_sweep)

    wb = sub.add_parser("weibayes", help="the full-activation Weibayes risk curves (Cox, chapter 6)")
    wb.add_argument("--json", action="store_true", help="print one JSON object")
    wb.set_defaults(func=cmd_weibayes)

    va = sub.add_parser("validate", help="the model against the study: every experiment, pass or fail")
    va.add_argument("--out", metavar="DIR", help="write the Markdown report, its figures and JSON here")
    va.add_argument("--quick", action="store_true", help="skip the 44-case sensitivity study")
    va.add_argument("--json", action="store_true", help='print {"cases": [...]} (exit 0 whether or not all pass)')
    va.set_defaults(func=cmd_validate)
    return p


def cmd_validate(a: argparse.Namespace) -> int:
    from .analysis import report
    from .studies.validation import run_validation

    j = run_validation(a.out, a.quick, progress=not a.json)
    return _emit(a, {"cases": j["cases"]} if a.json else j, lambda: report.validation(j))


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 done, 1 a study with failed cases, 2 an
    error, 130 interrupted)."""
    args = parser().parse_args(argv)
    if getattr(args, "chunk", None) is not None and args.chunk < 1:
        print(f"lumbar-fmu {args.command}: error: --chunk {args.chunk}: a chunk is 1 or more cases", file=sys.stderr)
        return 2
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print(f"lumbar-fmu {args.command}: interrupted; finished parts are kept, run the same command "
              "again to go on", file=sys.stderr)
        return 130
    except (LumbarFmuError, ValueError, FileNotFoundError, RuntimeError) as exc:
        print(f"lumbar-fmu {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
