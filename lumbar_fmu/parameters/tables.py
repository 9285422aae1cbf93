"""The model's data tables (``parameters/data/*.csv``). Each file opens with a ``#`` line that names
its source."""
from __future__ import annotations

import csv
import io
from functools import cache
from importlib import resources


def _text(name: str) -> str:
    return resources.files(__package__).joinpath("data", f"{name}.csv").read_text(encoding="utf-8")


@cache
def read_table(name: str) -> tuple[dict[str, str], ...]:
    """Rows of ``data/<name>.csv`` as dicts of strings, ``#`` lines skipped."""
    lines = [ln for ln in _text(name).splitlines() if ln.strip() and not ln.startswith("#")]
    return tuple(csv.DictReader(io.StringIO("\n".join(lines))))

