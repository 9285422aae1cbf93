"""The project stands on its own: nothing in it points at the planning documents it was built from
(their folder, "the brief"), and the study is cited by its name, not as "the seed". A word that is
a random-number seed (``--seed``, ``seed=``, the LHS study's ``seed``) or the FMI 3.0 API's
``seed`` argument is not a citation."""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

#: what may not appear in any tracked file (case-insensitive)
FORBIDDEN = [r"shared/(spec|data)", r"\.\./shared\b", r"\bthe brief\b", r"\bbrief section", r"\bbrief'?s\b",
             r"\bthe seed\b", r"\bseed (study|table)\b", r"\bseed's\b", r"lumbar-model\.md", r"fmu-interface\.md",
             r"seats-and-pulses\.md"]


def _tracked() -> list[Path]:
    out = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=REPO, capture_output=True,
                         text=True, check=True).stdout.split()
    return [REPO / f for f in out if (REPO / f).is_file() and not f.endswith((".png", ".xml", ".ipynb"))
            and f != "tests/meta/test_self_contained.py"]


def test_no_file_points_outside_the_project_or_calls_the_study_the_seed():
    pattern = re.compile("|".join(FORBIDDEN), re.IGNORECASE)
    hits = []
    for path in _tracked():
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        for n, line in enumerate(text.splitlines(), 1):
            if pattern.search(line):
                hits.append(f"{path.relative_to(REPO)}:{n}: {line.strip()[:120]}")
    assert not hits, "\n".join(hits)


def test_the_check_finds_what_it_looks_for():
    pattern = re.compile("|".join(FORBIDDEN), re.IGNORECASE)
    for line in ("see ../shared/spec/lumbar-model.md", "as the brief says", "the seed's Table 15",
                 "(brief section 9)"):
        assert pattern.search(line), line
    for line in ("--seed 1", "sensitivity(44, seed=1)", "const fmi3Float64 seed[]"):
        assert not pattern.search(line), line
