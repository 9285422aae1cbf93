"""Run LumbarSpine.fmu in fmpy on a pulse: the FMU user's path, used by ``lumbar-fmu demo`` and tests."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .layout import CONTRACT_JOINTS
from .pulses import parse_pulse
from .subjects import get_subject

OUTPUTS = ([f"{j}.{k}" for j in CONTRACT_JOINTS for k in ("Fz", "Fx", "My")]
           + ["T12L1.Fz_peak", "risk.T12L1", "DRIz", "lumbar_load_peak", "iap.p", "seat.Fz", "torso.az",
              "pelvis.az", "valid"])


def input_signal(pulse, stop_time: float, interval: float) -> np.ndarray:
    """fmpy structured input array (time, seat.az, seat.ax) sampled every ``interval`` seconds."""
    p = parse_pulse(pulse)
    t = np.arange(0.0, stop_time + 0.5 * interval, interval)
    sig = np.zeros(len(t), dtype=[("time", float), ("seat.az", float), ("seat.ax", float)])
    sig["time"] = t
    sig["seat.az"] = p.az(t)
    sig["seat.ax"] = p.ax(t)
    return sig


def simulate_pulse(fmu: "str | Path", pulse="faa-25.562-b1", subject="M50", stop_time: float | None = None,
                   output_interval: float = 1e-3, **kw):
    """fmpy ``simulate_fmu`` of ``fmu`` with ``pulse`` as its seat input; returns fmpy's result."""
    from fmpy import simulate_fmu

    p = parse_pulse(pulse)
    stop = p.duration + 0.150 if stop_time is None else stop_time
    output = kw.pop("output", OUTPUTS)
    return simulate_fmu(str(fmu), start_time=0.0, stop_time=stop, output_interval=output_interval,
                        input=input_signal(p, stop, output_interval), output=output,
                        start_values={"subject": get_subject(subject).code, **kw.pop("start_values", {})},
                        **kw)
