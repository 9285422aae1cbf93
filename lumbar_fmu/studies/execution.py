"""Running many cases: serially here, or on Dask (``dask.distributed``), with the results written
incrementally to Parquet so that an interrupted study restarted with the same arguments skips the
finished cases and loses nothing.

``execute(cases, out_dir, scheduler=...)``:

- the cases are cut into chunks of ``chunk`` consecutive cases; each finished chunk is written at
  once to ``out_dir/parts/part-NNNNN.parquet`` (through a temporary file and an atomic rename, so a
  kill never leaves half a part);
- ``out_dir/manifest.json`` fingerprints the case list: a restart with other arguments into the
  same folder is refused instead of mixing two studies;
- on a restart only the chunks without a part file run;
- ``scheduler``: ``"serial"`` (this process), ``None`` (a ``LocalCluster`` on this machine, one
  single-threaded worker process per core) or the address of a running scheduler
  (``tcp://host:8786``); the workers need lumbar-fmu installed;
- a progress bar (tqdm, on stderr) counts the cases while it runs;
- at the end the parts are gathered into ``out_dir/results.parquet``, sorted by case;
- the cases are checked before any work starts (``batch.check_cases``: one line per kind of error);
  a case that fails while it runs (it left the model's valid range) is a row with its ``error``,
  and ``info["failed"]`` counts them with the first error of each kind;
- a part file that is damaged, partial or not Parquet is detected at a restart and its chunk run
  again.
"""
from __future__ import annotations

import hashlib
import json
import os
import sys
import time
from pathlib import Path

from ..errors import InputError, StudyError, require
from .batch import check_cases, run_cases

__all__ = ["DEFAULT_CHUNK", "StudyError", "execute", "fingerprint"]

#: cases per chunk: a task of ~0.3 s on one core, so that Dask's per-task cost (~1 ms) stays small,
#: and six whole blocks of cases side by side (``solve.lanes``: LANES = 16)
DEFAULT_CHUNK = 96


def fingerprint(cases: list[dict]) -> str:
    """SHA-256 of the case list (what a restart must match)."""
    blob = json.dumps(cases, sort_keys=True, default=str).encode("utf-8")
    return hashlib.sha256(blob).hexdigest()


def _prepare(cases: list[dict], out_dir: Path, chunk: int, meta: dict) -> tuple[list[int], str]:
    """The chunks still to run, and the study's fingerprint."""
    parts = out_dir / "parts"
    parts.mkdir(parents=True, exist_ok=True)
    manifest = out_dir / "manifest.json"
    fp = fingerprint(cases)
    if manifest.is_file():
        old = json.loads(manifest.read_text(encoding="utf-8"))
        if old.get("fingerprint") != fp or old.get("chunk") != chunk:
            raise StudyError(f"{out_dir} holds the results of another study ({old.get('n_cases')} cases, "
                             f"{old.get('study', '?')}): use another --out folder or delete it")
    else:
        manifest.write_text(json.dumps({"fingerprint": fp, "chunk": chunk, "n_cases": len(cases), **meta},
                                       indent=2), encoding="utf-8")
    for tmp in parts.glob("*.tmp"):
        tmp.unlink()
    n_chunks = (len(cases) + chunk - 1) // chunk
    pending = []
    for i in range(n_chunks):
        path = parts / f"part-{i:05d}.parquet"
        expected = len(cases[i * chunk:(i + 1) * chunk])
        rows = _rows(path) if path.is_file() else expected
        if rows != expected:
            why = "not a readable Parquet file" if rows is None else f"{rows} of its {expected} rows"
            print(f"note: {path} is damaged or partial ({why}): its chunk runs again", file=sys.stderr)
            path.unlink()
        if not path.is_file():
            pending.append(i)
    return pending, fp


def _rows(path: Path) -> int | None:
    """Rows of a Parquet part, or None when it cannot be read."""
    try:
        import pyarrow.parquet as pq

        return pq.ParquetFile(path).metadata.num_rows
    except Exception:  # any unreadable file: a kill mid-write without the atomic rename, a stray file
        return None


def failure_summary(df: object) -> dict:
    """Failed cases of a result table: how many, and the first error of each kind."""
    if not len(df) or "status" not in df:
        return {"failed": 0, "errors": {}}
    failed = df[df["status"] != 0]
    first: dict[str, str] = {}
    for case, err in zip(failed["case"], failed["error"]):
        kind = str(err).split(":", 1)[0]
        first.setdefault(kind, f"case {case}: {err}")
    return {"failed": int(len(failed)), "errors": first}


def _write_part(df: object, path: Path) -> None:
    tmp = path.with_suffix(".tmp")
    df.to_parquet(tmp, index=False)
    os.replace(tmp, path)


class _Chunk:
    """A chunk's cases as one opaque argument: Dask would otherwise walk every value of every case
    looking for futures (0.5 s of the main process's time per 4,000 sensitivity cases)."""

    def __init__(self, cases: list[dict]):
        self.cases = cases


def _chunk_task(chunk: _Chunk):
    """What a worker runs: one chunk of cases (module-level so that Dask can pickle it)."""
    return run_cases(chunk.cases)


def execute(cases: list[dict], out_dir: "str | Path", *, scheduler: str | None = None, workers: int | None = None,
            chunk: int = DEFAULT_CHUNK, progress: bool = True, meta: dict | None = None,
            connect_timeout: float = 30.0) -> tuple:
    """Run ``cases`` (see ``batch``) and return all results as a DataFrame (also written to
    ``out_dir/results.parquet``). Returns ``(df, info)``; ``info`` has the wall time, the cases
    run now and the cases found finished from an earlier run."""
    pd = require("pandas", "studies")
    tqdm = require("tqdm", "studies").tqdm

    if not (isinstance(chunk, int) and chunk >= 1):
        raise InputError(f"chunk = {chunk!r} cases per task: it must be a whole number >= 1")
    check_cases(cases)
    out_dir = Path(out_dir)
    for k, c in enumerate(cases):
        c.setdefault("case", k)
    pending, study = _prepare(cases, out_dir, chunk, meta or {})
    parts = out_dir / "parts"
    chunks = {i: cases[i * chunk:(i + 1) * chunk] for i in pending}
    n_pending = sum(len(c) for c in chunks.values())
    bar = tqdm(total=len(cases), initial=len(cases) - n_pending, unit="case", disable=not progress,
               file=sys.stderr, desc=meta.get("study", "cases") if meta else "cases", smoothing=0.1)
    t0 = time.perf_counter()
    t_ready = t0
    workers_used = 1
    fresh: dict = {}  # the chunks run now, kept so that only the resumed parts are read back
    try:
        if scheduler == "serial":
            for i, cs in chunks.items():
                fresh[i] = run_cases(cs)
                _write_part(fresh[i], parts / f"part-{i:05d}.parquet")
                bar.update(len(cs))
        elif chunks:
            distributed = require("distributed", "studies")
            Client, LocalCluster, as_completed = (distributed.Client, distributed.LocalCluster,
                                                  distributed.as_completed)

            cluster = None
            if scheduler is None:
                n = workers or os.cpu_count() or 1
                # no dashboard, so no use for the workers' statistical profiler, which takes the GIL
                # from the computing thread every 10 ms
                with require("dask", "studies").config.set({"distributed.worker.profile.enabled": False}):
                    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=40)
                client = Client(cluster)
            else:
                try:
                    client = Client(scheduler, timeout=connect_timeout)
                except (OSError, TimeoutError) as exc:
                    raise StudyError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
            try:
                client.wait_for_workers(1, timeout=120)
                workers_used = len(client.scheduler_info()["workers"])
                t_ready = time.perf_counter()
                futures = {client.submit(_chunk_task, _Chunk(cs), key=f"lumbar-chunk-{i}-{study[:12]}", pure=False): i
                           for i, cs in chunks.items()}
                for fut in as_completed(futures):
                    i = futures[fut]
                    fresh[i] = fut.result()
                    _write_part(fresh[i], parts / f"part-{i:05d}.parquet")
                    bar.update(len(chunks[i]))
            finally:
                client.close()
                if cluster is not None:
                    cluster.close()
    finally:
        bar.close()
    wall = time.perf_counter() - t0
    n_chunks = (len(cases) + chunk - 1) // chunk
    tables = [fresh[i] if i in fresh else pd.read_parquet(parts / f"part-{i:05d}.parquet") for i in range(n_chunks)]
    df = pd.concat(tables, ignore_index=True) if tables else pd.DataFrame()
    if len(df):
        df = df.sort_values("case", kind="stable").reset_index(drop=True)
    if len(df) != len(cases) or (len(df) and df["case"].duplicated().any()):
        raise StudyError(f"{out_dir}: {len(df)} result rows for {len(cases)} cases")
    df.to_parquet(out_dir / "results.parquet", index=False)
    run_s = t0 + wall - t_ready
    return df, {**failure_summary(df), "cases": len(cases), "wall_s": wall, "startup_s": t_ready - t0,
                "cases_run": n_pending,
                "cases_resumed": len(cases) - n_pending, "workers": workers_used, "chunk": chunk,
                "cases_per_min": (n_pending / wall * 60.0) if n_pending and wall > 0 else None,
                "cases_per_min_after_startup": (n_pending / run_s * 60.0) if n_pending and run_s > 0 else None}
