"""Property-based tests of the text a user types (hypothesis): a pulse spec, a pulse CSV file and a
sweep spec either parse or raise a LumbarFmuError naming the problem, never anything else (which
the command line would show as a traceback)."""
from __future__ import annotations

import math
import string
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lumbar_fmu.errors import LumbarFmuError
from lumbar_fmu.experiments.pulses import Pulse, parse_pulse, read_csv_pulse
from lumbar_fmu.studies.sweep import read_spec, sweep_cases

#: reproducible in CI (the same examples every run), no example database left in the checkout
PROPERTY = settings(max_examples=150, derandomize=True, database=None, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])

numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6),
                    st.sampled_from([0, -0.0, 1e-300, 1e300, 500, 501, -500]))
number_text = st.one_of(numbers.map(repr), numbers.map(str), st.text("0123456789.-+eE", max_size=8))


def _parses_or_says_why(call) -> None:
    try:
        result = call()
    except LumbarFmuError as exc:
        assert str(exc).strip(), "an error with no message"
        return
    assert isinstance(result, Pulse)
    t = np.linspace(0.0, result.duration, 50)
    assert np.all(np.isfinite(result.az(t))) and np.all(np.isfinite(result.ax(t)))
    assert math.isfinite(result.peak_az) and abs(result.peak_az) <= 500 * 9.80665 * (1 + 1e-9)


pulse_specs = st.one_of(
    st.text(max_size=40),
    st.text(string.printable, max_size=40),
    st.builds(lambda a, b: f"halfsine:{a}g:{b}ms", number_text, number_text),
    st.builds(lambda a, b, c: f"triangle:{a}g:{b}ms:{c}ms", number_text, number_text, number_text),
    st.builds(lambda kind, parts: kind + ":" + ":".join(parts),
              st.sampled_from(["halfsine", "triangle", "HALFSINE", "sine", "", "faa-27.562-b1"]),
              st.lists(st.text("0123456789.gms-:", max_size=8), max_size=4)),
)


@PROPERTY
@given(spec=pulse_specs, units=st.sampled_from(["si", "g"]))
def test_a_pulse_spec_parses_or_raises_a_clear_error(spec, units):
    _parses_or_says_why(lambda: parse_pulse(spec, units))


csv_rows = st.lists(st.lists(number_text, min_size=0, max_size=4).map(",".join), max_size=8)
@st.composite
def tables(draw) -> str:
    """A time,az[,ax] table that is mostly well formed: increasing time (now and then a step back),
    accelerations within the bounds and beyond, now and then a NaN."""
    n = draw(st.integers(2, 8))
    steps = draw(st.lists(st.floats(1e-4, 0.05), min_size=n - 1, max_size=n - 1))
    az = draw(st.lists(st.floats(-6000.0, 6000.0), min_size=n, max_size=n))
    flaw = draw(st.sampled_from(["none"] * 4 + ["nan", "back"]))
    if flaw == "nan":
        az[draw(st.integers(0, n - 1))] = math.nan
    elif flaw == "back":
        steps[draw(st.integers(0, n - 2))] = -1e-3
    with_ax = draw(st.booleans())
    t = [0.0, *map(float, np.cumsum(steps))]
    rows = [f"{a!r},{b!r}" + (f",{b / 2!r}" if with_ax else "") for a, b in zip(t, az)]
    return "\n".join(["time,az,ax" if with_ax else "time,az", *rows])


csv_files = st.one_of(
    st.text(max_size=200),
    tables(),
    st.builds(lambda header, rows, junk: "\n".join([header, *rows, junk]),
              st.sampled_from(["time,az", "time,az,ax", "TIME, AZ", "az,time", "time", "", "# c\ntime,az"]),
              csv_rows, st.sampled_from(["", "#", "\n\n", ",,", "\x00", "1,2,3,4,5"])),
)


@settings(PROPERTY, max_examples=100)
@given(body=csv_files, units=st.sampled_from(["si", "g"]))
def test_a_pulse_csv_reads_or_raises_a_clear_error(body, units):
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "pulse.csv"
        f.write_text(body, encoding="utf-8", errors="surrogatepass")
        _parses_or_says_why(lambda: read_csv_pulse(f, units))


# -- sweep specs: structured TOML of plausible and implausible keys and values -----------------------------
def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v == math.inf else "-inf" if v == -math.inf else repr(v))
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return "{" + ", ".join(f'"{k}" = {_toml_value(x)}' for k, x in v.items()) + "}"


scalars = st.one_of(st.booleans(), st.integers(-10, 100), st.floats(-1e3, 1e3, allow_nan=False),
                    st.sampled_from([math.nan, math.inf, 0.0, -1.0]),
                    st.sampled_from(["M50", "F50", "F85", "M95", "relaxed", "tensed", "none", "sleepy",
                                     "rigid", "stroking", "cushion", "halfsine:{g}g:50ms", "halfsine:8g:50ms",
                                     "{g}", "seated", "subfailure", "flying", ""]),
                    st.text(max_size=6))
values = st.one_of(scalars, st.lists(scalars, max_size=3),
                   st.dictionaries(st.sampled_from(["stroking", "cushion", "limit_load_g", "ComSF", "x"]),
                                   st.one_of(scalars, st.lists(scalars, max_size=2)), max_size=2))
keys = st.sampled_from(["name", "experiment", "subjects", "activations", "pulse", "g", "seats", "duration",
                        "seat_params", "variables", "pulse_scale", "dt", "muscles", "iap", "x", "subject"])
specs = st.dictionaries(keys, values, max_size=6)


@settings(PROPERTY, max_examples=120)
@given(spec=specs)
def test_a_sweep_spec_makes_cases_or_raises_a_clear_error(spec):
    text = "\n".join(f"{k} = {_toml_value(v)}" for k, v in spec.items())
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "spec.toml"
        f.write_text(text, encoding="utf-8", errors="surrogatepass")
        try:
            cases = sweep_cases(read_spec(f))
        except LumbarFmuError as exc:
            assert str(exc).strip()
            return
    assert cases and all(isinstance(c, dict) and "case" in c for c in cases)


@settings(PROPERTY, max_examples=60)
@given(text=st.text(max_size=120))
def test_random_text_as_a_sweep_spec_is_a_clear_error(text):
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "spec.toml"
        f.write_text(text, encoding="utf-8", errors="surrogatepass")
        try:
            sweep_cases(read_spec(f))
        except LumbarFmuError as exc:
            assert str(exc).strip()
