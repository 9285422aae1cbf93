"""Where the load went: the axial force across each level's cut, split by the path that carries it.

At joint j the cut separates the bodies above it (j + 1 ... T11 with the torso) from those below
(the abdomen counts below). The axial load across the cut, along the joint's axis and compression
positive, is the sum of five paths (``kernels/dynamics.py`` evaluates them with the forces):

- ``joint``: the intervertebral joint itself (disc, ligaments, facets): its Fz;
- ``muscles``: the muscle strands that span the cut (active and passive fibre force); a strand in
  tension pulls the upper part down, so its share is negative: it adds to the joint's load;
- ``tissue``: the passive trunk tissue columns (pelvis to T11);
- ``iap``: the intra-abdominal pressure, pushing diaphragm and pelvic floor apart: positive;
- ``abdomen``: the ties that hang the abdominal contents on the vertebrae above the cut.

The total is what Newton's law gives for the free part above the cut (sum of m (a + g) along the
axis); a share is a path's force over that total (shares sum to 1, and may be negative or > 1).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..kernels.layout import (
    NJ, OUT_FZ, OUT_PATH_ABDOMEN, OUT_PATH_IAP, OUT_PATH_MUSCLE, OUT_PATH_TISSUE, OUT_PATH_TOTAL,
)
from ..parameters.anatomy import JOINT_NAMES

#: path name -> first output column (NJ columns, kernel joint order)
PATH_COLUMNS = {"joint": OUT_FZ, "muscles": OUT_PATH_MUSCLE, "tissue": OUT_PATH_TISSUE, "iap": OUT_PATH_IAP,
                "abdomen": OUT_PATH_ABDOMEN}
PATHS = tuple(PATH_COLUMNS)


def path_histories(rec: np.ndarray) -> dict[str, np.ndarray]:
    """Each path's axial force (n, NJ) in N, from recorded outputs ``rec`` (layout OUT_*)."""
    return {p: rec[:, c:c + NJ] for p, c in PATH_COLUMNS.items()}


def total_history(rec: np.ndarray) -> np.ndarray:
    """The whole axial load across each cut (n, NJ), N: the paths' sum (the kernel's)."""
    return rec[:, OUT_PATH_TOTAL:OUT_PATH_TOTAL + NJ]


def _row(rec: np.ndarray, k: int, j: int) -> dict:
    forces = {p: float(rec[k, c + j]) for p, c in PATH_COLUMNS.items()}
    total = float(rec[k, OUT_PATH_TOTAL + j])
    row = {"total_N": total, **{f"{p}_N": f for p, f in forces.items()}}
    row["share"] = {p: (f / total if total != 0.0 else float("nan")) for p, f in forces.items()}
    return row


def load_path_block(rec: np.ndarray, time: np.ndarray, joints: tuple[str, ...]) -> dict:
    """The JSON block: per level, the paths at rest (t = 0, row 0) and at that level's peak
    compression, forces in N and shares of the total."""
    out = {}
    for name in joints:
        j = JOINT_NAMES.index(name)
        k = int(np.argmax(rec[:, OUT_FZ + j]))
        out[name] = {"static": _row(rec, 0, j), "at_peak": {"t_ms": float(time[k] * 1e3), **_row(rec, k, j)}}
    return out


def load_path_plot_file(path: "str | Path") -> Path:
    """The load-path figure's file beside a run's plot ``path``: ``<stem>_load_paths<suffix>``."""
    path = Path(path)
    return path.with_name(f"{path.stem}_load_paths{path.suffix or '.png'}")
