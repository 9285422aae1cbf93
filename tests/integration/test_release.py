"""A release that installs: the sdist and the wheel build, and the wheel alone, installed into a
clean virtual environment with no source tree beside it, runs the demo and the quick validation."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

from lumbar_fmu import __version__

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def dist(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("dist")
    p = subprocess.run([sys.executable, "-m", "build", "--no-isolation", "--outdir", str(out), str(REPO)],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    return out


def test_the_wheel_carries_the_package_its_build_and_its_licences(dist):
    wheel = dist / f"lumbar_fmu-{__version__}-py3-none-any.whl"
    names = set(zipfile.ZipFile(wheel).namelist())
    info = f"lumbar_fmu-{__version__}.dist-info"
    for need in ("lumbar_fmu/cli.py", "lumbar_fmu/_build/native/native_core.h", "lumbar_fmu/_build/native_build.py",
                 "lumbar_fmu/parameters/data/muscle_strands.csv", "seats/data/seat_parameters.csv",
                 f"{info}/licenses/LICENSE", f"{info}/licenses/NOTICE", f"{info}/entry_points.txt"):
        assert need in names, need
    assert not any(n.startswith(("tests/", "docs/", "tools/")) or n.endswith((".nbi", ".nbc", ".pyc"))
                   for n in names)
    meta = zipfile.ZipFile(wheel).read(f"{info}/METADATA").decode()
    assert "License-Expression: Apache-2.0" in meta and "Classifier: Topic :: Scientific/Engineering" in meta
    assert "# lumbar-fmu" in meta  # the README is the long description


def test_the_sdist_carries_the_sources_tests_and_docs(dist):
    names = tarfile.open(dist / f"lumbar_fmu-{__version__}.tar.gz").getnames()
    root = f"lumbar_fmu-{__version__}/"
    for need in ("pyproject.toml", "README.md", "CHANGELOG.md", "LICENSE", "NOTICE", "docs/conf.py", "docs/model.md",
                 "tests/conftest.py", "build/native/native_core.h", "examples/fmu_in_fmpy.ipynb"):
        assert root + need in names, need
    assert not any("/docs/generated/" in n or "/docs/_build/" in n for n in names)


def test_the_wheel_installs_into_a_clean_venv_and_runs_the_demo_and_validation(dist, tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=300)
    py = venv / "bin" / "python"
    wheel = dist / f"lumbar_fmu-{__version__}-py3-none-any.whl"
    p = subprocess.run([str(py), "-m", "pip", "install", "-q", str(wheel)], capture_output=True, text=True,
                       timeout=900)
    assert p.returncode == 0, p.stderr[-3000:]
    work = tmp_path / "work"
    work.mkdir()
    # nothing of the source tree: not on the path, not in the working folder, a cache of its own
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "LUMBAR_FMU", "VIRTUAL_ENV"))}
    env.update(PATH=f"{venv / 'bin'}:{env.get('PATH', '/usr/bin:/bin')}", LUMBAR_FMU_CACHE=str(tmp_path / "cache"),
               MPLBACKEND="Agg")
    where = subprocess.run([str(py), "-c", "import lumbar_fmu; print(lumbar_fmu.__file__)"], capture_output=True,
                           text=True, cwd=work, env=env, check=True).stdout.strip()
    assert where.startswith(str(venv)), where
    demo = subprocess.run([str(venv / "bin" / "lumbar-fmu"), "demo", "--out", "demo"], capture_output=True,
                          text=True, cwd=work, env=env, timeout=1200)
    assert demo.returncode == 0, demo.stderr[-3000:]
    expected = [ln for ln in _readme_demo_lines() if ln.strip() and ln.strip() != "..."]
    for line in expected:
        assert line in demo.stdout.splitlines(), (line, demo.stdout)
    assert (work / "demo" / "LumbarSpine.fmu").exists() and (work / "demo" / "demo.png").exists()
    val = subprocess.run([str(venv / "bin" / "lumbar-fmu"), "validate", "--quick", "--json"], capture_output=True,
                         text=True, cwd=work, env=env, timeout=1200)
    assert val.returncode == 0, val.stderr[-3000:]
    installed = json.loads(val.stdout)["cases"]
    # the installed wheel computes what this source tree computes, case by case
    from lumbar_fmu.studies.validation import run_validation

    here = run_validation(None, quick=True, progress=False)["cases"]
    assert [c["name"] for c in installed] == [c["name"] for c in here] and len(here) >= 10
    for mine, theirs in zip(here, installed):
        assert theirs["model"] == pytest.approx(mine["model"], rel=1e-9), mine["name"]
        assert theirs["pass"] == mine["pass"], mine["name"]


def _readme_demo_lines() -> list[str]:
    """The lines of the README's first fenced block without a language: what the demo prints."""
    block, opened = None, None
    for line in (REPO / "README.md").read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            if block is None:
                block, opened = [], line[3:].strip()
            elif opened == "":
                return block
            else:
                block = None
        elif block is not None:
            block.append(line)
    raise AssertionError("the README shows no output block")
