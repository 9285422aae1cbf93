"""Muscle activation states (Cox, chapter 3): the 11 target activations a run holds.

States: ``none`` (no active muscle; the passive tissue and the IAP remain), ``relaxed`` and
``tensed`` (named, per subject: this model's optimised states, ``data/activation_states.csv``,
written by ``tools/optimise_states.py``), ``relaxed-study``/``tensed-study`` (the study's own M50
states, ``muscle_activations.csv``, Cox, Tables 9 and 10), and custom: 11 values in 0-1, a list or
a dict keyed by group. The FMU's ``activation`` parameter numbers them (``ACTIVATION_CODES``).
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import ActivationError
from .anatomy import GROUPS
from .subjects import get_subject
from .tables import read_table

NG = len(GROUPS)
STATES = ("none", "relaxed", "tensed")
STUDY_STATES = ("relaxed-study", "tensed-study")
#: the FMU's ``activation`` parameter: code -> state (3: the custom ``act.*`` values)
ACTIVATION_CODES = {0: "none", 1: "relaxed", 2: "tensed", 3: "custom"}
DEFAULT_ACTIVATION = "relaxed"


def _study_states() -> dict[str, np.ndarray]:
    rows = read_table("muscle_activations")
    order = {r["variable"].replace("ACT", ""): r for r in rows}
    return {k: np.array([float(order[g][k]) for g in GROUPS]) for k in ("relaxed", "tensed")}


def _named_states() -> dict[tuple[str, str], np.ndarray]:
    return {(r["subject"], r["state"]): np.array([float(r[g]) for g in GROUPS])
            for r in read_table("activation_states")}


def activation_targets(state: object, subject: "str | int" = "M50") -> np.ndarray:
    """The 11 target activations of ``state`` for ``subject`` (see the module docstring)."""
    subj = get_subject(subject)
    if isinstance(state, str):
        key = state.strip().lower()
        if key == "none":
            return np.zeros(NG)
        if key in STUDY_STATES:
            return _study_states()[key.split("-")[0]].copy()
        if key in STATES:
            named = _named_states()
            if (subj.name, key) not in named:
                raise ActivationError(f"no {key} state for {subj.name} in activation_states.csv")
            return named[(subj.name, key)].copy()
        raise ActivationError(f"unknown activation state {state!r}: accepted "
                              f"{', '.join(STATES + STUDY_STATES)}, or 11 values in 0-1 "
                              f"(groups {', '.join(GROUPS)})")
    if isinstance(state, dict):
        unknown = set(state) - set(GROUPS)
        if unknown:
            raise ActivationError(f"unknown muscle groups {sorted(unknown)}: accepted {', '.join(GROUPS)}")
        a = np.array([float(state.get(g, 0.0)) for g in GROUPS])
    else:
        a = np.asarray(state, dtype=float).ravel()
        if a.shape != (NG,):
            raise ActivationError(f"a custom activation needs {NG} values (groups {', '.join(GROUPS)}), "
                                  f"got {a.size}")
    bad = [(GROUPS[i], float(x)) for i, x in enumerate(a) if not (math.isfinite(x) and 0.0 <= x <= 1.0)]
    if bad:
        g, x = bad[0]
        raise ActivationError(f"activation of {g} = {x!r} outside the accepted range 0-1")
    return a


def state_label(state: object) -> str:
    """The name of ``state`` (``custom`` for values)."""
    return state if isinstance(state, str) else "custom"
