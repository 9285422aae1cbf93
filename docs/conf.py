"""Sphinx configuration of the lumbar-fmu documentation (``sphinx-build -W docs docs/_build/html``).

The validation page is generated at build time: ``lumbar-fmu validate``'s matrix and figures are
computed by the installed model and written to ``docs/generated/`` before Sphinx reads the pages,
so the page cannot drift from what the model does. ``LUMBAR_FMU_DOCS_QUICK=1`` leaves out the
44-case sensitivity study (as ``validate --quick``).
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from lumbar_fmu import __version__  # noqa: E402

project = "lumbar-fmu"
author = "the lumbar-fmu developers"
copyright = "2026, the lumbar-fmu developers"
release = version = __version__

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinxarg.ext",
]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
exclude_patterns = ["_build", "generated/*.md", "Thumbs.db", ".DS_Store"]
html_theme = "furo"
html_title = f"lumbar-fmu {release}"
html_static_path: list[str] = []
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
napoleon_google_docstring = True
napoleon_numpy_docstring = True
nitpicky = False


def _validation(app: object) -> None:
    """Run the validation matrix into ``docs/generated/`` (the page includes it)."""
    from lumbar_fmu.studies.validation import run_validation

    import logging

    logging.getLogger("distributed").setLevel(logging.WARNING)  # the sensitivity study's cluster
    out = HERE / "generated"
    out.mkdir(exist_ok=True)
    quick = os.environ.get("LUMBAR_FMU_DOCS_QUICK", "0") == "1"
    run_validation(str(out), quick=quick, progress=False)


def setup(app: object) -> None:
    app.connect("builder-inited", _validation)
