"""The golden cases: a fixed set of runs whose outputs are pinned in ``results.json``.

Each case is computed through the public API (``run``, ``sacral_displacement``, the FMU in fmpy),
and reduced to a flat dict of numbers: per joint the peak Fz, Fx, My with their times and the
minimum Fz, the static loads, the IAP, risk, DRIz, lumbar load and the seat's response.
``python tests/golden/regenerate.py`` rewrites ``results.json``: do it only on purpose, and say why
in the commit message.
"""
from __future__ import annotations

import numpy as np

from lumbar_fmu.layout import (
    CONTRACT_JOINTS, GROUPS, JOINT_NAMES, OUT_FX, OUT_FZ, OUT_IAP, OUT_MUSCLE, OUT_MY, TR_DRI_XMAX,
    TR_ENERGY_AT_PEAK, TR_MIN_FZ, TR_PEAK_FX, TR_PEAK_FZ, TR_PEAK_MY, TR_T_FX, TR_T_FZ, TR_T_MY,
)

#: custom activation of the golden set
CUSTOM = {"LUMULT": 0.2, "RECTABD": 0.1, "PSOAS": 0.05}

#: name -> (kind, arguments)
CASES: dict[str, tuple[str, dict]] = {
    "potted-bare-subfailure": ("potted", dict(case="subfailure")),
    "potted-bare-failure": ("potted", dict(case="failure")),
    "potted-relaxed-subfailure": ("potted", dict(case="subfailure", activation="relaxed")),
    "potted-tensed-subfailure": ("potted", dict(case="subfailure", activation="tensed")),
    "potted-F85-bare-subfailure": ("potted", dict(case="subfailure", subject="F85")),
    "seated-M50-faa25": ("run", dict(pulse="faa-25.562-b1", subject="M50")),
    "seated-F50-faa25": ("run", dict(pulse="faa-25.562-b1", subject="F50")),
    "seated-F85-faa25": ("run", dict(pulse="faa-25.562-b1", subject="F85")),
    "seated-M50-halfsine10": ("run", dict(pulse="halfsine:10g:100ms", subject="M50")),
    "seated-F50-halfsine10": ("run", dict(pulse="halfsine:10g:100ms", subject="F50")),
    "seated-F85-halfsine10": ("run", dict(pulse="halfsine:10g:100ms", subject="F85")),
    "seated-M50-tensed-halfsine10": ("run", dict(pulse="halfsine:10g:100ms", activation="tensed")),
    "seated-M50-bare-halfsine10": ("run", dict(pulse="halfsine:10g:100ms", activation="none",
                                                muscles=False, iap=False)),
    "seated-M50-custom-halfsine10": ("run", dict(pulse="halfsine:10g:100ms", activation=CUSTOM)),
    "seated-M50-faa25-spine": ("run", dict(pulse="faa-25.562-b1-spine")),
    "seated-M50-ubb15": ("run", dict(pulse="ubb-halfsine-15g-10ms")),
    "seat-rigid-faa27": ("run", dict(pulse="faa-27.562-b1", seat="rigid")),
    "seat-cushion-faa27": ("run", dict(pulse="faa-27.562-b1", seat="cushion")),
    "seat-stroking-faa27": ("run", dict(pulse="faa-27.562-b1", seat="stroking")),
    "seat-suspension-faa27": ("run", dict(pulse="faa-27.562-b1", seat="suspension")),
    "tetanus-M50": ("tetanus", dict(subject="M50")),
    "tetanus-F50": ("tetanus", dict(subject="F50")),
    "fmu-M50-faa25-1ms": ("fmu", dict(pulse="faa-25.562-b1", output_interval=1e-3)),
}

#: the cases a fast check runs (the meta-test of the net's strength)
FAST = ("potted-bare-subfailure", "potted-bare-failure", "potted-relaxed-subfailure",
        "seated-M50-halfsine10", "seated-F85-halfsine10", "seated-M50-bare-halfsine10",
        "seated-M50-custom-halfsine10", "seated-M50-faa25-spine", "seat-cushion-faa27",
        "seat-stroking-faa27", "seat-suspension-faa27", "tetanus-M50")


def _joints(track, rec, static, dt) -> dict:
    out = {}
    for name in CONTRACT_JOINTS:
        j = JOINT_NAMES.index(name)
        out.update({f"{name}.Fz_peak": track[TR_PEAK_FZ + j], f"{name}.t_Fz": track[TR_T_FZ + j],
                    f"{name}.Fz_min": track[TR_MIN_FZ + j],
                    f"{name}.Fx_peak": track[TR_PEAK_FX + j], f"{name}.t_Fx": track[TR_T_FX + j],
                    f"{name}.My_peak": track[TR_PEAK_MY + j], f"{name}.t_My": track[TR_T_MY + j],
                    f"{name}.Fz_static": static[OUT_FZ + j], f"{name}.Fx_static": static[OUT_FX + j],
                    f"{name}.My_static": static[OUT_MY + j]})
    return out


def _run(args: dict) -> dict:
    from lumbar_fmu import run

    r = run(**args)
    j = r.to_json()
    out = _joints(r.track, r.rec, r.static, r.dt)
    out.update({"risk_T12L1": j["risk"]["T12L1"], "DRIz": j["DRIz"], "DRI_xmax": r.track[TR_DRI_XMAX],
                "lumbar_load_peak": j["lumbar_load_peak"], "seat_Fz_peak": j["seat_Fz_peak"],
                "torso_az_peak": j["torso_az_peak"], "pelvis_az_peak": j["pelvis_az_peak"],
                "iap_static": j["iap"]["static_Pa"], "iap_peak": j["iap"]["peak_Pa"],
                "iap_min": j["iap"]["min_Pa"], "status": r.status, "dt": r.dt,
                "duration": j["duration_s"]})
    for i, g in enumerate(GROUPS):
        out[f"muscle.{g}.static"] = r.static[OUT_MUSCLE + i]
        out[f"muscle.{g}.peak"] = float(np.max(r.rec[:, OUT_MUSCLE + i]))
    for k, v in j["seat"].items():
        if k != "name":
            out[f"seat.{k}"] = float(v)
    return out


def _potted(args: dict) -> dict:
    from lumbar_fmu import sacral_displacement

    e = sacral_displacement(**args)
    static = np.zeros(OUT_IAP + 1)
    static[OUT_FZ:OUT_FZ + 7] = e.fz[0]
    static[OUT_FX:OUT_FX + 7] = e.fx[0]
    static[OUT_MY:OUT_MY + 7] = e.my[0]
    track = np.zeros(TR_T_MY + 7)
    track[TR_PEAK_FZ:TR_PEAK_FZ + 7] = e.peak_fz
    track[TR_T_FZ:TR_T_FZ + 7] = e.t_fz
    track[TR_PEAK_FX:TR_PEAK_FX + 7] = e.peak_fx
    track[TR_PEAK_MY:TR_PEAK_MY + 7] = e.peak_my
    track[TR_MIN_FZ:TR_MIN_FZ + 7] = np.min(e.fz, axis=0)
    t_fx = e.time[np.argmax(np.abs(e.fx), axis=0)]
    t_my = e.time[np.argmax(np.abs(e.my), axis=0)]
    track[TR_T_FX:TR_T_FX + 7] = t_fx
    track[TR_T_MY:TR_T_MY + 7] = t_my
    out = {k: v for k, v in _joints(track, None, static, None).items() if not k.startswith("T11T12")}
    out.update({"energy_at_peak": e.energy_at_peak, "risk_T12L1": e.risk, "D": e.peak_displacement,
                "status": e.status})
    assert TR_ENERGY_AT_PEAK  # the energy is the kernel's own running integral
    return out


def _tetanus(args: dict) -> dict:
    from lumbar_fmu.weibayes import tetanic_force

    return {"T12L1_tetanic": tetanic_force(args["subject"])}


def _fmu(args: dict, fmu_path) -> dict:
    from lumbar_fmu.fmu_run import simulate_pulse

    res = simulate_pulse(fmu_path, args["pulse"], output_interval=args["output_interval"])
    out = {}
    for name in CONTRACT_JOINTS:
        for k in ("Fz", "Fx", "My"):
            h = res[f"{name}.{k}"]
            i = int(np.argmax(h)) if k == "Fz" else int(np.argmax(np.abs(h)))
            out[f"{name}.{k}_peak"] = float(h[i])
            out[f"{name}.t_{k}"] = float(res["time"][i])
            out[f"{name}.{k}_static"] = float(h[0])
    for k in ("T12L1.Fz_peak", "risk.T12L1", "DRIz", "lumbar_load_peak"):
        out[k] = float(res[k][-1])
    out["iap_peak"] = float(np.max(res["iap.p"]))
    out["iap_min"] = float(np.min(res["iap.p"]))
    out["seat_Fz_peak"] = float(np.max(res["seat.Fz"]))
    out["dt"] = args["output_interval"]
    return out


def compute(name: str, fmu_path=None) -> dict[str, float]:
    """The flat outputs of golden case ``name`` (the FMU case needs ``fmu_path``)."""
    kind, args = CASES[name]
    if kind == "run":
        out = _run(args)
    elif kind == "potted":
        out = _potted(args)
    elif kind == "tetanus":
        out = _tetanus(args)
    else:
        out = _fmu(args, fmu_path)
    return {k: float(v) for k, v in out.items()}
