"""The example notebooks (``examples/*.ipynb``) run top to bottom in a fresh kernel of this very
Python, draw their figures, and print what the model computes: the FMU's numbers against
``lumbar_fmu.run`` of the same pulse, the seat table against ``compare_seats``, both run here.

Each notebook runs on a copy in a temporary folder (nothing is written into the repository); the
FMU notebook takes the LumbarSpine.fmu the session already built (``LUMBAR_FMU_EXAMPLES_FMUS``)."""
from __future__ import annotations

import base64
import itertools
import json
import os
import re
import shutil
import sys
from html.parser import HTMLParser
from pathlib import Path

import nbclient
import nbformat
import pytest
from jupyter_client.kernelspec import KernelSpecManager

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SEATS = ("rigid", "cushion", "stroking", "suspension")
SUBJECTS = ("M50", "F50", "F85")
NUMBER = r"(-?\d+(?:\.\d+)?)"


@pytest.fixture(scope="module")
def kernels(tmp_path_factory) -> Path:
    """A folder for JUPYTER_PATH whose ``python3`` kernelspec runs this interpreter (and its
    ipykernel): a python3 kernelspec of the user's or the system's cannot run the notebooks on
    another Python."""
    root = tmp_path_factory.mktemp("jupyter")
    spec = root / "kernels" / "python3"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "Python 3 (the test's interpreter)", "language": "python"}))
    return root


def _execute(name: str, workdir: Path, kernels: Path, env: dict) -> nbformat.NotebookNode:
    """Run a copy of ``examples/<name>`` in ``workdir``; the executed notebook."""
    shutil.copy(EXAMPLES / name, workdir / name)
    nb = nbformat.read(workdir / name, as_version=4)
    before = sorted(p.name for p in EXAMPLES.iterdir())
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("JUPYTER_PATH", os.pathsep.join(filter(None, [str(kernels), os.environ.get("JUPYTER_PATH")])))
        for key, value in env.items():
            mp.setenv(key, value)
        assert KernelSpecManager().get_kernel_spec("python3").argv[0] == sys.executable
        nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                resources={"metadata": {"path": str(workdir)}}).execute()
    assert sorted(p.name for p in EXAMPLES.iterdir()) == before  # it wrote nothing next to the original
    return nb


@pytest.fixture(scope="module")
def fmu_nb(tmp_path_factory, kernels, lumbar_fmu_path):
    work = tmp_path_factory.mktemp("nb_fmu")
    return _execute("fmu_in_fmpy.ipynb", work, kernels, {"LUMBAR_FMU_EXAMPLES_FMUS": str(lumbar_fmu_path.parent)})


@pytest.fixture(scope="module")
def seat_nb(tmp_path_factory, kernels):
    work = tmp_path_factory.mktemp("nb_seats")
    nb = _execute("seat_comparison.ipynb", work, kernels, {})
    assert (work / "compare_seats.png").read_bytes().startswith(b"\x89PNG")
    return nb


# -- reading the executed notebook -----------------------------------------------------------------
def _cell(nb, tag: str):
    cells = [c for c in nb.cells if tag in c.metadata.get("tags", [])]
    assert len(cells) == 1, (tag, len(cells))
    return cells[0]


def _text(cell) -> str:
    """What the cell printed (its streams)."""
    return "".join(o.text for o in cell.outputs if o.output_type == "stream" and o.name == "stdout")


def _html(cell) -> str:
    return next(o.data["text/html"] for o in cell.outputs if "text/html" in o.get("data", {}))


class _Rows(HTMLParser):
    """The rows (lists of cell texts) of an HTML table, as pandas writes a DataFrame."""

    def __init__(self):
        super().__init__()
        self.rows, self._cell = [], None

    def handle_starttag(self, tag, attrs):
        if tag == "tr":
            self.rows.append([])
        elif tag in ("td", "th"):
            self._cell = ""

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self.rows[-1].append(self._cell.strip())
            self._cell = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data


def _table(cell) -> list[list[str]]:
    parser = _Rows()
    parser.feed(_html(cell))
    return parser.rows


def _assert_ran_clean_with_figures(nb, n_plots: int):
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert all(c.execution_count is not None for c in code)
    errors = [o for c in code for o in c.outputs if o.output_type == "error"]
    assert not errors, [f"{o.ename}: {o.evalue}" for o in errors]
    plots = [c for c in code if "plot" in c.metadata.get("tags", [])]
    assert len(plots) == n_plots
    for c in plots:
        pngs = [o.data["image/png"] for o in c.outputs if "image/png" in o.get("data", {})]
        assert len(pngs) == 1, c.source[:80]
        assert base64.b64decode(pngs[0]).startswith(b"\x89PNG")
        assert len(pngs[0]) > 10_000  # a drawn figure, not an empty canvas


def _close(value: float, reference: float, rel: float, printed: float = 0.0) -> bool:
    """``value`` (printed to ``printed`` resolution) within ``rel`` of ``reference``."""
    return abs(value - reference) <= rel * abs(reference) + printed / 2 + 1e-12


# -- the FMU in fmpy ---------------------------------------------------------------------------------
def test_the_fmu_notebook_runs_clean_and_draws_its_figures(fmu_nb):
    _assert_ran_clean_with_figures(fmu_nb, 2)
    ports = _text(_cell(fmu_nb, "ports"))
    for line in (r"seat\.az\s+input\s+Real\s+m/s2", r"T12L1\.Fz\s+output\s+Real\s+N", r"risk\.T12L1\s+output",
                 r"subject\s+parameter\s+Integer"):
        assert re.search(line, ports), line


def test_the_fmu_notebook_runs_the_fmu_the_session_built(fmu_nb, lumbar_fmu_path):
    assert _text(_cell(fmu_nb, "build")).strip() == f"FMU: {lumbar_fmu_path}"


def test_the_fmus_half_sine_is_the_python_apis(fmu_nb):
    from lumbar_fmu import run

    r = run("halfsine:10g:100ms", subject="M50")
    t12, l5, risk, driz = map(float, re.fullmatch(
        rf"T12/L1 peak {NUMBER} N, L5/S1 {NUMBER} N, risk {NUMBER}%, DRIz {NUMBER}\n",
        _text(_cell(fmu_nb, "halfsine"))).groups())
    assert _close(t12, r.peak["T12L1"]["Fz"], 0.01, 1.0)
    assert _close(l5, r.peak["L5S1"]["Fz"], 0.01, 1.0)
    assert _close(risk, 100 * r.risk_t12l1, 0.01, 0.1)
    assert _close(driz, r.driz, 0.01, 0.1)
    fmu_peak, api_peak, diff = map(float, re.search(
        rf"T12/L1 peak: FMU {NUMBER} N, API {NUMBER} N, difference \+?{NUMBER} %",
        _text(_cell(fmu_nb, "api"))).groups())
    assert _close(api_peak, r.peak["T12L1"]["Fz"], 1e-9, 0.01)
    assert _close(fmu_peak, r.peak["T12L1"]["Fz"], 0.01, 0.01)
    assert _close(diff, 100 * (fmu_peak - api_peak) / api_peak, 0.0, 0.002)
    # the figure's joints peak where the first run's outputs do
    joints = dict(re.findall(r"(\w+) (\d+)", _text(_cell(fmu_nb, "joints")).split(":", 1)[1]))
    assert list(joints) == ["T11T12", "T12L1", "L1L2", "L2L3", "L3L4", "L4L5", "L5S1"]
    assert (float(joints["T12L1"]), float(joints["L5S1"])) == (round(t12), round(l5))


def test_the_fmus_subjects_are_the_python_apis(fmu_nb):
    from lumbar_fmu import run

    rows = {m[0]: (float(m[1]), float(m[2])) for m in
            re.findall(rf"^(M50|F50|F85)\s+{NUMBER}\s+{NUMBER}$", _text(_cell(fmu_nb, "subjects")), re.MULTILINE)}
    assert list(rows) == list(SUBJECTS)
    for name, (peak, risk_pct) in rows.items():
        r = run("halfsine:10g:100ms", subject=name)
        assert _close(peak, r.peak["T12L1"]["Fz"], 0.01, 0.1), name
        assert _close(risk_pct, 100 * r.risk_t12l1, 0.01, 0.01), name
    assert len({p for p, _ in rows.values()}) == 3  # the subject parameter reached the FMU


def test_the_fmus_two_slams_with_and_without_the_backrest_and_control(fmu_nb):
    from lumbar_fmu import run

    text = _text(_cell(fmu_nb, "slams"))
    held, loose = (tuple(map(float, re.search(rf"^{label}\s+{NUMBER}\s+{NUMBER}\s+{NUMBER}\s+{NUMBER}$", text,
                                                re.MULTILINE).groups()))
                   for label in ("backrest, postural control", "open loop, no backrest"))
    r = run("slams:20g:50ms:2x:5s", subject="M50", duration=10.0)
    static = float(r.joint("T12L1")[0])
    assert _close(held[0], r.peak["T12L1"]["Fz"], 0.01, 1.0)
    # held: back at rest between the slams, and the second slam loads it like the first
    assert _close(held[1], static, 0.05, 0.1)
    assert _close(held[2], held[0], 0.01, 1.0)
    # open loop, no backrest: the switches reached the FMU and the second slam finds another posture
    assert not _close(loose[2], held[2], 0.05)
    assert not _close(loose[1], static, 0.05)


# -- seats and a pulse sweep ------------------------------------------------------------------------
def test_the_seat_notebook_runs_clean_and_draws_its_figures(seat_nb):
    _assert_ran_clean_with_figures(seat_nb, 2)


def test_the_seat_table_is_compare_seats(seat_nb):
    from lumbar_fmu import compare_seats

    rows = _table(_cell(seat_nb, "seat-table"))
    header = rows[0][1:]
    assert header == ["T12L1_peak_N", "risk_pct", "DRIz", "stroke_cm", "compression_cm", "bottomed"]
    shown = {r[0]: dict(zip(header, r[1:])) for r in rows if r and r[0] in SEATS}
    assert list(shown) == list(SEATS)
    comp = compare_seats("faa-27.562-b1", subject="M50")
    for row in comp.rows():
        got = shown[row["seat"]]
        assert _close(float(got["T12L1_peak_N"]), row["T12L1_Fz_peak_N"], 1e-6, 0.1), row["seat"]
        assert _close(float(got["risk_pct"]), 100 * row["risk_T12L1"], 1e-6, 0.01), row["seat"]
        assert _close(float(got["DRIz"]), row["DRIz"], 1e-6, 0.01), row["seat"]
        assert _close(float(got["stroke_cm"]), 100 * row["stroke_used_m"], 1e-6, 0.01), row["seat"]
        assert got["bottomed"] == str(row["bottomed"]), row["seat"]
    peaks = {s: float(v["T12L1_peak_N"]) for s, v in shown.items()}
    assert peaks["stroking"] < peaks["rigid"]  # what an energy-absorbing seat is for


def test_the_sweep_risk_rises_with_the_pulse_and_matches_the_api(seat_nb):
    from lumbar_fmu import run

    rows = _table(_cell(seat_nb, "sweep-table"))
    g = next(r for r in rows if r and r[0] == "g")[1:]
    assert g == ["5", "10", "15", "20", "25"]
    risk = {r[0]: [float(v) for v in r[1:]] for r in rows if r and r[0] in SEATS}
    assert list(risk) == list(SEATS)
    assert all(len(v) == len(g) for v in risk.values())
    rigid = risk["rigid"]
    assert all(b > a for a, b in itertools.pairwise(rigid)), rigid
    # the rigid seat's floor is the seat pan: the 10 g case is the API's seat-pan run
    assert _close(rigid[g.index("10")], 100 * run("halfsine:10g:100ms", subject="M50").risk_t12l1, 1e-6, 0.01)
    assert all(0.0 <= v <= 100.0 for row in risk.values() for v in row)
