"""The documentation site builds with warnings as errors, and what it shows is the product's: the
command-line reference lists every command of the parser, the API reference every public name, and
the validation page the matrix that the model computes while the site is built."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
DOCS = REPO / "docs"


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site")
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, "-m", "sphinx", "-E", "-W", "--keep-going", "-q", "-b", "html",
                        str(DOCS), str(out)], capture_output=True, text=True, timeout=900, env=env, cwd=REPO)
    assert p.returncode == 0, p.stdout[-4000:] + p.stderr[-4000:]
    return out


def _page(site: Path, name: str) -> str:
    return (site / f"{name}.html").read_text(encoding="utf-8")


def test_every_page_of_the_table_of_contents_is_built(site):
    for page in ("index", "getting-started", "fmu", "seats", "studies", "examples", "model", "validation",
                 "performance", "api", "cli", "development", "changelog"):
        assert (site / f"{page}.html").stat().st_size > 5000, page


def test_the_cli_reference_lists_every_command_and_option_of_the_parser(site):
    import argparse

    from lumbar_fmu.cli import parser

    html = _page(site, "cli")
    sub = next(a for a in parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, p in sub.choices.items():
        assert f">{name}<" in html or f"{name}</" in html, name
        for action in p._actions:
            for opt in action.option_strings:
                if opt.startswith("--"):
                    assert opt in html, (name, opt)


def test_the_api_reference_documents_the_public_functions(site):
    html = _page(site, "api")
    for name in ("lumbar_fmu.run", "lumbar_fmu.sacral_displacement", "lumbar_fmu.compare_seats",
                 "lumbar_fmu.build_all", "lumbar_fmu.studies.batch.run_cases", "lumbar_fmu.fmi.cosim.cosim",
                 "lumbar_fmu.studies.validation.run_validation", "lumbar_fmu.errors.ModelRangeError"):
        assert f'id="{name}"' in html, name


def test_the_validation_page_shows_the_matrix_the_model_computed(site):
    rows = json.loads((DOCS / "generated" / "validation.json").read_text(encoding="utf-8"))["cases"]
    assert len(rows) >= 19
    html = _page(site, "validation")
    for r in rows:
        assert r["name"] in html, r["name"]
        assert f"{r['model']:.4g}" in html, (r["name"], r["model"])
    # the figures of the report are on the page and were copied into the site
    images = sorted(p.name for p in (DOCS / "generated").glob("*.png"))
    assert len(images) >= 5
    for name in images:
        assert name in html and (site / "_images" / name).exists(), name
