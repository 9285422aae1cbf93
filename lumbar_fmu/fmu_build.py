"""Locate and run the FMU build logic that lives in the repository's ``build/`` folder.

Installed from a wheel, ``build/`` ships inside the package as ``lumbar_fmu/_build``; in a source
checkout it is ``<repo>/build``. The module is loaded under a unique name.
"""
from __future__ import annotations

import importlib.util
import sys
from pathlib import Path


def build_dir() -> Path:
    """The folder holding the FMU entry scripts and ``fmu_build.py``."""
    here = Path(__file__).resolve().parent
    for cand in (here / "_build", here.parent / "build"):
        if (cand / "fmu_build.py").is_file():
            return cand
    raise FileNotFoundError("the FMU build scripts (build/fmu_build.py) are not installed")


def _module():
    name = "lumbar_fmu_build_logic"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, build_dir() / "fmu_build.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


def build_all(out_dir=".") -> list[Path]:
    """Write every FMU of the project into ``out_dir``; returns their paths."""
    return _module().build_all(out_dir)


def build_lumbar_spine(out_dir=".") -> Path:
    """Write ``LumbarSpine.fmu`` into ``out_dir``."""
    return _module().build_lumbar_spine(out_dir)
