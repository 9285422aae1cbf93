"""Results kept on disk between processes, so that the next process (a CLI call, a Dask worker, a
rerun of a study) loads in a fraction of a millisecond what took milliseconds to seconds to solve:
static equilibria with their internal step (``Simulation(..., disk=True)``, keyed by every array
and value of the model: ``model_digest``, so any change to a model, in its files or in memory, is
a new entry) and the studies' optimised activation states.

An entry is found by a hash of its key, in a folder of the package version and the state of its
sources: the size and modification time of every file of ``lumbar_fmu`` and ``seats``, their data
tables included (a ``stat`` per file, 2-3 ms once per process). Folders of other sources beyond the
three most recent are removed when the current one is first made. Entries are written through a
temporary file and an atomic rename (any number of processes may share the folder); one that
cannot be read is solved again and rewritten; a folder that cannot be written only means no
caching. An optimised activation state is keyed by its inputs (subject, state, parameter sets):
a constant changed in memory, not in its file, needs ``LUMBAR_FMU_DISK_CACHE=0`` or ``clear()``.

Where: ``$LUMBAR_FMU_CACHE/results`` (the native build's cache root), else
``$XDG_CACHE_HOME/lumbar-fmu/results`` or ``~/.cache/lumbar-fmu/results``.
``LUMBAR_FMU_DISK_CACHE=0`` turns it off.
"""
from __future__ import annotations

import dataclasses
import hashlib
import os
import pickle
import shutil
import tempfile
from functools import cache
from pathlib import Path

import numpy as np

from ..version import __version__

#: the environment variable that turns the disk cache off (``0``, ``off``, ``no`` or ``false``)
SWITCH = "LUMBAR_FMU_DISK_CACHE"


def cache_root() -> Path:
    """The package's cache root: ``LUMBAR_FMU_CACHE``, else ``$XDG_CACHE_HOME/lumbar-fmu``, else
    ``~/.cache/lumbar-fmu``."""
    base = os.environ.get("LUMBAR_FMU_CACHE")
    if base:
        return Path(base)
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "lumbar-fmu"


def enabled() -> bool:
    """Whether results are kept on disk (``LUMBAR_FMU_DISK_CACHE``)."""
    return os.environ.get(SWITCH, "1").strip().lower() not in ("0", "off", "no", "false")


@cache
def source_state() -> str:
    """A hash of the package version and of the name, size and modification time of every source
    and data file the results come from."""
    import seats

    package = Path(__file__).resolve().parents[1]
    h = hashlib.sha256(__version__.encode())
    roots = [package, Path(seats.__file__).parent]
    for root in roots:
        for dirpath, dirnames, filenames in os.walk(root):
            dirnames[:] = sorted(d for d in dirnames if d != "__pycache__")
            for name in sorted(filenames):
                if name.endswith((".pyc", ".nbi", ".nbc")):
                    continue
                st = os.stat(os.path.join(dirpath, name))
                h.update(f"{os.path.relpath(os.path.join(dirpath, name), root)}|{st.st_size}|{st.st_mtime_ns}"
                         .encode())
    return h.hexdigest()[:20]


#: folders of other source states kept beside the current one (the most recently made), for
#: installations used in turn
KEEP_STATES = 3


@cache
def _folder() -> Path | None:
    """This source state's folder, made once per process (the other states' beyond the
    ``KEEP_STATES`` newest removed then); None when it cannot be made."""
    base = cache_root() / "results"
    here = base / source_state()
    try:
        if not here.is_dir():
            if base.is_dir():
                others = sorted((d for d in base.iterdir() if d.is_dir() and d.name != here.name),
                                key=lambda d: d.stat().st_mtime, reverse=True)
                for old in others[KEEP_STATES:]:
                    shutil.rmtree(old, ignore_errors=True)
            here.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return here


def _path(kind: str, key: tuple) -> Path | None:
    folder = _folder() if enabled() else None
    if folder is None:
        return None
    digest = hashlib.sha256(repr(key).encode()).hexdigest()[:32]
    return folder / kind / f"{digest}.pkl"


def load(kind: str, key: tuple) -> object | None:
    """The entry of ``key`` among ``kind``'s (None when there is none, it cannot be read, or it
    was written for another key)."""
    path = _path(kind, key)
    if path is None or not path.is_file():
        return None
    try:
        with open(path, "rb") as f:
            stored_key, value = pickle.load(f)
    except Exception:  # a damaged or foreign file: solved again, and rewritten
        return None
    return value if stored_key == repr(key) else None


def store(kind: str, key: tuple, value: object) -> None:
    """Keep ``value`` as the entry of ``key`` among ``kind``'s (nothing when the folder cannot be
    written)."""
    path = _path(kind, key)
    if path is None:
        return
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(fd, "wb") as f:
            pickle.dump((repr(key), value), f, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, path)
        tmp = None
    except OSError:
        return
    finally:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)


def clear() -> None:
    """Remove every entry of this source state."""
    folder = _folder()
    if folder is not None:
        shutil.rmtree(folder, ignore_errors=True)
        _folder.cache_clear()


def model_digest(model: object) -> str:
    """A hash of every field of a model dataclass: its arrays' types, shapes and bytes, its other
    values' ``repr``."""
    h = hashlib.sha256()
    for f in dataclasses.fields(model):
        v = getattr(model, f.name)
        h.update(f.name.encode())
        if isinstance(v, np.ndarray):
            h.update(f"{v.dtype}{v.shape}".encode())
            h.update(np.ascontiguousarray(v).tobytes())
        else:
            h.update(repr(v).encode())
    return h.hexdigest()


def remembered(kind: str, key: tuple, compute) -> object:
    """The entry of ``key`` among ``kind``'s, or else ``compute()``'s value, stored."""
    value = load(kind, key)
    if value is None:
        value = compute()
        store(kind, key, value)
    return value
