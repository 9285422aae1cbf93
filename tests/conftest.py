"""Shared fixtures. The FMU is built from scratch once per test session."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"


@pytest.fixture(scope="session")
def fmu_dir(tmp_path_factory) -> Path:
    from lumbar_fmu import build_all

    out = tmp_path_factory.mktemp("fmus")
    build_all(out)
    return out


@pytest.fixture(scope="session")
def lumbar_fmu_path(fmu_dir) -> Path:
    return fmu_dir / "LumbarSpine.fmu"


@pytest.fixture()
def cli_env():
    env = dict(os.environ)
    env.setdefault("MPLBACKEND", "Agg")
    return env
