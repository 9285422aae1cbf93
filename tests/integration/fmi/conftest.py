import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))


@pytest.fixture(scope="session", params=["native", "pythonfmu"])
def backend(request) -> str:
    """Each FMU backend in turn: the FMI behaviour tests run on both."""
    return request.param


@pytest.fixture(scope="session")
def backend_dir(backend, fmu_dir, pythonfmu_dir) -> Path:
    """The folder holding the FMUs of ``backend``."""
    return fmu_dir if backend == "native" else pythonfmu_dir


@pytest.fixture(scope="session")
def lumbar_fmu_path(backend_dir) -> Path:
    return backend_dir / "LumbarSpine.fmu"
