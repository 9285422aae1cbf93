"""The regression net's strength on a representative subset: each of these constants, changed by
+2 %, makes a test fail (``tools/net_strength.py`` runs every constant). The subset is the
constants a 10 % change of slipped past the earlier suite, and one of each kind."""
import importlib.util
from pathlib import Path

import pytest

TOOL = Path(__file__).resolve().parents[2] / "tools" / "net_strength.py"
SUBSET = ("K_COMPRESSION_QS_T12L1", "K_BEND_UPPER_NM_PER_DEG", "DRI_OMEGA", "TAU_ACTIVATION",
          "CONTACT_STIFFNESS", "IAP_MAX_RISE", "suspension.natural_frequency", "stroking.limit_load_g")


@pytest.fixture(scope="module")
def scratch():
    spec = importlib.util.spec_from_file_location("net_strength", TOOL)
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    s = tool.Scratch()
    yield s
    s.close()


@pytest.mark.parametrize("name", SUBSET)
def test_a_two_percent_change_is_caught(scratch, name):
    test, _ = scratch.caught_by(name)
    assert test is not None and not test.startswith("(pytest exit"), f"{name}: {test}"
