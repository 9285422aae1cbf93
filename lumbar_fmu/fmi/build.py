"""Locate and run the FMU build logic that lives in the repository's ``build/`` folder.

Installed from a wheel, ``build/`` ships inside the package as ``lumbar_fmu/_build``; in a source
checkout it is ``<repo>/build``. The module is loaded under a unique name.
"""
from __future__ import annotations

from collections.abc import Callable
import importlib.util
import sys
from pathlib import Path


def build_dir() -> Path:
    """The folder holding the FMU build logic (``fmu_build.py``) and the FMU bootstrap."""
    package = Path(__file__).resolve().parents[1]
    for cand in (package / "_build", package.parent / "build"):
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


#: the native FMUs' platforms (``lumbar-fmu build --platforms``; their zig targets and binaries
#: folders: ``build/native_build.py``'s PLATFORMS and BINARY_FOLDERS, which a test holds to this list)
PLATFORMS = ("linux64", "win64", "darwin64", "aarch64-linux", "aarch64-darwin")

#: the FMU backends (``build/fmu_build.py``): native, the default (no Python at run time), and
#: pythonfmu (the FMU embeds the host's Python)
BACKENDS = ("native", "pythonfmu")


def build_all(out_dir: "str | Path" = ".", progress: Callable | None = None, backend: str = "native",
              platforms: "tuple[str, ...] | None" = None) -> list[Path]:
    """Write every FMU of the project into ``out_dir`` with ``backend`` (see ``build/fmu_build.py``),
    native binaries for ``platforms`` (``PLATFORMS``; default all); returns the paths written.
    ``progress(message)`` is told of each step."""
    return _module().build_all(out_dir, progress, backend, platforms)


def build_lumbar_spine(out_dir: "str | Path" = ".", backend: str = "native", progress: Callable | None = None,
                       fmi_version: str = "2.0", platforms: "tuple[str, ...] | None" = None) -> Path:
    """Write ``LumbarSpine.fmu`` (FMI 2.0) or ``LumbarSpine_fmi3.fmu`` (FMI 3.0) into ``out_dir``."""
    return _module().build_lumbar_spine(out_dir, backend, progress, fmi_version, platforms)


def build_seat_fmu_ssp(seat_fmu: "str | Path", out_dir: "str | Path" = ".", mapping: "str | dict | None" = None,
                       subject: str = "M50", activation: str = "relaxed", seat_params: dict | None = None,
                       progress: Callable | None = None) -> Path:
    """Write the SSP package that couples the user's ``seat_fmu`` to LumbarSpine.fmu into
    ``out_dir/ssp`` (``lumbar-fmu build --ssp-with``)."""
    return _module().build_seat_fmu_ssp(seat_fmu, out_dir, mapping, subject, activation, seat_params, progress)


def prepare_native(jobs: list[tuple[str, str]], platforms: "tuple[str, ...] | None" = None) -> None:
    """Fill the native build's cache (``build/fmu_build.py``; ``build_all`` runs it in a second
    process)."""
    _module().prepare_native(jobs, platforms)


def build_system(kind: str, out_dir: "str | Path" = ".", fmi_version: str = "2.0",
                 progress: Callable | None = None, platforms: "tuple[str, ...] | None" = None) -> Path:
    """Write the native seat-plus-occupant FMU of seat ``kind`` (``LumbarSpine<Seat>.fmu``, FMI 3.0:
    ``LumbarSpine<Seat>_fmi3.fmu``) into ``out_dir``: the monolithic solve, the floor acceleration in."""
    return _module().build_system(kind, out_dir, progress, fmi_version, platforms)


def build_seat(kind: str, out_dir: "str | Path" = ".", backend: str = "native", fmi_version: str = "2.0",
               progress: Callable | None = None, platforms: "tuple[str, ...] | None" = None) -> Path:
    """Write the seat FMU of ``kind`` (FMI 3.0: its ``_fmi3`` twin) into ``out_dir``."""
    return _module().build_seat(kind, out_dir, backend, progress, fmi_version, platforms)
