"""Data tables of the model (CSV). Each file opens with a ``#`` line that names its source."""
from __future__ import annotations

import csv
import io
from functools import lru_cache
from importlib import resources


@lru_cache(maxsize=None)
def read_table(name: str) -> tuple[dict[str, str], ...]:
    """Rows of ``lumbar_fmu/data/<name>.csv`` as dicts of strings, ``#`` lines skipped."""
    text = resources.files(__name__).joinpath(f"{name}.csv").read_text(encoding="utf-8")
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    return tuple(csv.DictReader(io.StringIO("\n".join(lines))))


def source_line(name: str) -> str:
    """The ``#`` source line that opens ``<name>.csv``."""
    text = resources.files(__name__).joinpath(f"{name}.csv").read_text(encoding="utf-8")
    first = text.splitlines()[0]
    return first.lstrip("# ").strip()
