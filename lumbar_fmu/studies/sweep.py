"""Population and design sweeps from a small spec file (TOML, or YAML when PyYAML is there).

A spec names the grid: subjects, activation states, a pulse and its severity, seats and their
parameters, and optionally study variables; every combination is a case (``batch.py``)::

    name = "crash seat"
    experiment = "seated"          # or "subfailure"
    subjects = ["M50", "F50", "F85"]
    activations = ["relaxed"]
    pulse = "halfsine:{g}g:100ms"  # {g} takes each value of g
    g = [5, 10, 15, 20, 25, 30]
    seats = ["rigid", "stroking", "suspension"]
    duration = 0.25                # s, optional

    [seat_params.stroking]         # a grid of this seat's parameters (others: their defaults)
    limit_load_g = [12.0, 14.5]

    [variables]                    # optional: study variables (parameters.study_variables), a value or a list
    ComSF = [1.5, 2.0, 2.5]

Any other top-level key with a list is one more grid axis (e.g. ``pulse_scale``). The results go
to Parquet through ``cluster.execute``, with a plot of T12/L1 risk against the severity per seat,
one panel per subject.
"""
from __future__ import annotations

import itertools
from pathlib import Path

from seats.parameters import SeatError, check_kind, values

from ..analysis.summary import json_text
from ..errors import CaseError, MissingExtraError, SpecError, require, seat_error
from ..model.assembly import design_occupant_mass
from ..parameters.study_variables import study_variables
from ..parameters.subjects import get_subject
from .batch import check_cases
from .execution import DEFAULT_CHUNK, execute

__all__ = ["SpecError", "read_spec", "sweep", "sweep_cases"]

RESERVED = {"name", "experiment", "subjects", "activations", "seats", "seat_params", "variables", "pulse",
            "duration", "x"}


def read_spec(path: "str | Path") -> dict:
    """The sweep spec of the TOML (or YAML) file ``path`` as a dict."""
    path = Path(path)
    if not path.is_file():
        raise SpecError(f"sweep spec {path} does not exist")
    text = path.read_text(encoding="utf-8")
    try:
        if path.suffix.lower() in (".yaml", ".yml"):
            spec = require("yaml", "studies").safe_load(text)
        else:
            import tomllib

            spec = tomllib.loads(text)
    except MissingExtraError:
        raise
    except Exception as exc:
        raise SpecError(f"sweep spec {path}: {exc}") from None
    if not isinstance(spec, dict):
        raise SpecError(f"sweep spec {path}: expected a table of keys")
    return spec


def _list(v: object) -> list:
    return list(v) if isinstance(v, (list, tuple)) else [v]


def sweep_cases(spec: dict) -> list[dict]:
    """Every case of the grid ``spec`` describes."""
    try:
        return _cases(spec)
    except SeatError as exc:
        raise seat_error(exc) from None


def _cases(spec: dict) -> list[dict]:
    experiment = spec.get("experiment", "seated")
    subjects = [get_subject(s).name for s in _list(spec.get("subjects", ["M50"]))]
    activations = _list(spec.get("activations", ["relaxed"]))
    seats = [check_kind(s) for s in _list(spec.get("seats", ["rigid"]))]
    seat_params = spec.get("seat_params", {}) or {}
    variables = spec.get("variables", {}) or {}
    for key, table in (("seat_params", seat_params), ("variables", variables)):
        if not isinstance(table, dict):
            raise SpecError(f"{key} = {table!r}: expected a table ([{key}] ...)")
    for s, params in seat_params.items():
        if not isinstance(params, dict):
            raise SpecError(f"seat_params.{s} = {params!r}: expected a table of parameter = value(s)")
        if s not in seats:
            raise SpecError(f"seat_params.{s}: {s} is not among the seats {seats}")
        for k, v in params.items():  # names and ranges checked early
            for x in _list(v):
                values(s, design_occupant_mass(), **{k: x})
    known = {v.name for v in study_variables()}
    bad = sorted(set(variables) - known)
    if bad:
        raise SpecError(f"unknown study variable(s) {', '.join(bad)}: accepted {', '.join(sorted(known))}")
    axes = {k: _list(v) for k, v in spec.items() if k not in RESERVED and isinstance(v, list)}
    fixed = {k: v for k, v in spec.items() if k not in RESERVED and not isinstance(v, (list, dict))}
    for k in ("pulse", "duration"):
        if k in spec:
            fixed[k] = spec[k]
    var_axes = {k: _list(v) for k, v in variables.items()}
    cases = []
    for subject, activation, seat in itertools.product(subjects, activations, seats):
        sp = seat_params.get(seat, {})
        sp_axes = {f"seat.{k}": _list(v) for k, v in sp.items()}
        grid = {**axes, **var_axes, **sp_axes}
        keys = list(grid)
        for combo in itertools.product(*(grid[k] for k in keys)):
            cases.append({"experiment": experiment, "subject": subject, "activation": activation,
                          "seat": seat, **fixed, **dict(zip(keys, combo))})
    for i, c in enumerate(cases):
        c["case"] = i
    if not cases:
        raise SpecError("the sweep spec makes no case")
    try:
        check_cases(cases)
    except CaseError as exc:
        raise SpecError(f"sweep spec: {exc}") from None
    return cases


def severity_key(spec: dict) -> str:
    """The grid axis the risk plot puts on x: ``x`` if given, else ``g`` or ``pulse_scale``."""
    if "x" in spec:
        return spec["x"]
    for k in ("g", "pulse_scale"):
        if k in spec and isinstance(spec[k], list):
            return k
    return "pulse_scale"


def sweep(spec_path: "str | Path", out: "str | Path" = "sweep", *, scheduler: str | None = None,
          workers: int | None = None, plots: bool = True, progress: bool = True,
          chunk: int | None = None) -> tuple:
    """Run the sweep of ``spec_path`` into ``out``; returns (DataFrame, info)."""
    spec = read_spec(spec_path)
    cases = sweep_cases(spec)
    out = Path(out)
    name = spec.get("name", Path(spec_path).stem)
    table, info = execute(cases, out, scheduler=scheduler, workers=workers, progress=progress,
                          chunk=chunk or DEFAULT_CHUNK, meta={"study": f"sweep {name}"})
    info["cases"] = len(cases)
    if plots and spec.get("experiment", "seated") == "seated":
        from ..analysis.plotting import plot_sweep_risk

        info["plot"] = str(plot_sweep_risk(table, severity_key(spec), out / "risk_vs_severity.png",
                                           spec.get("name", "")))
    (out / "sweep.json").write_text(json_text({"spec": spec, **info}), encoding="utf-8")
    return table, info
