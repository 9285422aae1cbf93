"""Shared fixtures. The FMU is built from scratch once per test session."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def fmu_dir(tmp_path_factory) -> Path:
    """Every FMU of ``lumbar-fmu build`` (the native backend), built now; a developer iterating on
    tests may name a folder that ``lumbar-fmu build`` wrote from this very tree in
    LUMBAR_FMU_TEST_FMUS instead (CI never does)."""
    from lumbar_fmu import build_all

    given = os.environ.get("LUMBAR_FMU_TEST_FMUS")
    if given:
        return Path(given)
    out = tmp_path_factory.mktemp("fmus")
    build_all(out)
    return out


@pytest.fixture(scope="session")
def pythonfmu_dir(tmp_path_factory) -> Path:
    """LumbarSpine.fmu and the seat FMUs of the pythonfmu backend (``build --backend pythonfmu``)."""
    from lumbar_fmu import build_lumbar_spine, build_seat
    from seats.parameters import KINDS

    out = tmp_path_factory.mktemp("fmus_pythonfmu")
    build_lumbar_spine(out, backend="pythonfmu")
    for kind in KINDS:
        build_seat(kind, out, backend="pythonfmu")
    return out


@pytest.fixture(scope="session")
def lumbar_fmu_path(fmu_dir) -> Path:
    return fmu_dir / "LumbarSpine.fmu"


@pytest.fixture()
def cli_env():
    env = dict(os.environ)
    env.setdefault("MPLBACKEND", "Agg")
    return env
