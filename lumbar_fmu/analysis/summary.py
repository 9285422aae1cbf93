"""The one result summary of every run: the peaks per joint, the injury block (risk, DRIz, lumbar
load, the 14 CFR 25.562 check) and the seat block of the JSON outputs, from a run's running peaks
(``track``, tracked every internal step) or from recorded histories (an FMU's outputs in a host).
"""
from __future__ import annotations

import numpy as np

from ..kernels.layout import (
    NJ, OUT_FX, OUT_FZ, OUT_MY, TR_MAX_FX, TR_MAX_MY, TR_MIN_FX, TR_MIN_FZ, TR_MIN_MY, TR_PEAK_FX,
    TR_PEAK_FZ, TR_PEAK_MY, TR_T_FX, TR_T_FZ, TR_T_MY,
)
from ..parameters import constants as C
from ..parameters.anatomy import CONTRACT_JOINTS, JOINT_NAMES
from .risk import faa_lumbar, risk_summary, t12l1_risk

#: per-joint peak quantities (arrays in kernel order): Fz is the largest compression, Fx and My the
#: value of largest magnitude (signed), t_* their times
PEAK_KEYS = ("Fz", "t_Fz", "Fz_min", "Fx", "t_Fx", "Fx_max", "Fx_min", "My", "t_My", "My_max", "My_min")


def track_peaks(track: np.ndarray) -> dict[str, np.ndarray]:
    """The per-joint peaks (``PEAK_KEYS``) of a run's running peaks ``track`` (layout TR_*)."""
    cols = {"Fz": TR_PEAK_FZ, "t_Fz": TR_T_FZ, "Fz_min": TR_MIN_FZ, "Fx": TR_PEAK_FX, "t_Fx": TR_T_FX,
            "Fx_max": TR_MAX_FX, "Fx_min": TR_MIN_FX, "My": TR_PEAK_MY, "t_My": TR_T_MY,
            "My_max": TR_MAX_MY, "My_min": TR_MIN_MY}
    return {k: np.array(track[c:c + NJ], dtype=float) for k, c in cols.items()}


def history_peaks(time: np.ndarray, fz: np.ndarray, fx: np.ndarray, my: np.ndarray) -> dict[str, np.ndarray]:
    """The per-joint peaks (``PEAK_KEYS``) of histories ``fz``, ``fx``, ``my`` (n, NJ) at ``time``."""
    time = np.asarray(time, float)
    j = np.arange(fz.shape[1])
    kz, kx, km = np.argmax(fz, axis=0), np.argmax(np.abs(fx), axis=0), np.argmax(np.abs(my), axis=0)
    return {"Fz": fz[kz, j], "t_Fz": time[kz], "Fz_min": fz.min(axis=0), "Fx": fx[kx, j],
            "t_Fx": time[kx], "Fx_max": fx.max(axis=0), "Fx_min": fx.min(axis=0), "My": my[km, j],
            "t_My": time[km], "My_max": my.max(axis=0), "My_min": my.min(axis=0)}


def header_block(subject: str, activation: str, pulse: object, duration: float) -> dict:
    """The JSON keys that say what ran: subject, activation, pulse, duration (s)."""
    return {"subject": subject, "activation": activation, "pulse": pulse.describe(),
            "duration_s": float(duration)}


def joint_block(peaks: dict[str, np.ndarray], joints: tuple[str, ...] = CONTRACT_JOINTS) -> dict:
    """The JSON ``peak`` block: per joint (top down) Fz, t_Fz, Fx, t_Fx, My, t_My."""
    return {name: {k: float(peaks[k][JOINT_NAMES.index(name)])
                   for k in ("Fz", "t_Fz", "Fx", "t_Fx", "My", "t_My")} for name in joints}


def loads_block(out: np.ndarray, joints: tuple[str, ...] = CONTRACT_JOINTS) -> dict:
    """Per joint the loads Fz, Fx, My of one output vector (layout OUT_*), e.g. the static ones."""
    return {n: {"Fz": float(out[OUT_FZ + JOINT_NAMES.index(n)]), "Fx": float(out[OUT_FX + JOINT_NAMES.index(n)]),
                "My": float(out[OUT_MY + JOINT_NAMES.index(n)])} for n in joints}


def injury_block(subject: "str | int", t12l1_peak: float, lumbar_load_peak: float | None = None,
                 driz: float | None = None) -> dict:
    """The JSON injury keys: ``risk`` (the subject's T12/L1 risk with the peak that produced it and
    the named curves), and with a seated run ``DRIz``, ``lumbar_load_peak``, the 25.562 check."""
    out = {"risk": risk_summary(float(t12l1_risk(t12l1_peak, subject)), t12l1_peak)}
    if driz is not None:
        out["DRIz"] = float(driz)
        out["DRIz_limits"] = {"5pct_risk": C.DRI_5PCT, "AEP-55": C.DRI_AEP55_LIMIT}
    if lumbar_load_peak is not None:
        out["lumbar_load_peak"] = float(lumbar_load_peak)
        out["faa_25_562_lumbar"] = faa_lumbar(lumbar_load_peak)
    return out


def seat_block(name: str, pan_az: np.ndarray, seat_z: np.ndarray | None = None,
               stroke: np.ndarray | None = None, energy: np.ndarray | None = None,
               force_peak: float | None = None, bottomed: bool | None = None) -> dict:
    """The JSON ``seat`` block: the pan acceleration peak, and for a seat with an element its
    stroke, absorbed energy, largest compression, peak element force and bottoming."""
    out = {"name": name, "pan_az_peak_mps2": float(np.max(np.abs(pan_az)))}
    if name == "stroking":
        out["pan_az_note"] = ("the limit load caps the absorber's force, not the bucket's acceleration: "
                              "while the occupant's force on the bucket is still below its share of the "
                              "limit load (the buttock tissue is being compressed) the bucket accelerates "
                              "faster than limit_load_g")
    if name != "rigid":  # a user's seat FMU reports what its mapped ports give
        out.update({"stroke_used_m": float(np.max(stroke)) if stroke is not None else 0.0,
                    "energy_absorbed_J": float(np.max(energy)) if energy is not None else 0.0})
        if seat_z is not None:
            out["max_compression_m"] = float(max(0.0, -np.min(seat_z)))
        if force_peak is not None:
            out["peak_seat_force_N"] = float(force_peak)
        if bottomed is not None:
            out["bottomed"] = bool(bottomed)
    return out



def strict(obj, path: str = "", non_finite: list | None = None):
    """``obj`` with every NaN or infinite number replaced by None (strict JSON has no such
    tokens); their paths are appended to ``non_finite``. NumPy scalars and arrays become plain."""
    if isinstance(obj, dict):
        return {k: strict(v, f"{path}.{k}" if path else str(k), non_finite) for k, v in obj.items()}
    if isinstance(obj, (list, tuple, np.ndarray)):
        return [strict(v, f"{path}[{i}]", non_finite) for i, v in enumerate(obj)]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        if np.isfinite(obj):
            return float(obj)
        if non_finite is not None:
            non_finite.append(path)
        return None
    return obj


def json_text(obj: dict, indent: int | None = 2) -> str:
    """The strict JSON text of a result: NaN and infinities as null, listed under ``non_finite``
    (what could not be computed, e.g. a correlation with a constant response)."""
    import json

    bad: list = []
    clean = strict(obj, non_finite=bad)
    if bad:
        clean["non_finite"] = bad
    return json.dumps(clean, indent=indent, allow_nan=False, default=str)
