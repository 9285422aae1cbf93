"""Run LumbarSpine.fmu in fmpy on a pulse: the FMU user's path, used by ``lumbar-fmu demo`` and tests."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..experiments.pulses import Pulse, parse_pulse
from ..parameters.constants import RUN_TAIL
from ..parameters.subjects import get_subject
from .variables import lumbar_spine_variables, output_names

#: the outputs fmpy records by default: every output but the muscle tensions
OUTPUTS = [n for n in output_names(lumbar_spine_variables()) if not n.startswith("muscle.")]


def input_signal(pulse: "str | Pulse", stop_time: float, interval: float) -> np.ndarray:
    """fmpy structured input array (time, seat.az, seat.ax) sampled every ``interval`` seconds."""
    p = parse_pulse(pulse)
    t = np.arange(0.0, stop_time + 0.5 * interval, interval)
    sig = np.zeros(len(t), dtype=[("time", float), ("seat.az", float), ("seat.ax", float)])
    sig["time"] = t
    sig["seat.az"] = p.az(t)
    sig["seat.ax"] = p.ax(t)
    return sig


def simulate_pulse(fmu: "str | Path", pulse: "str | Pulse" = "faa-25.562-b1", subject: "str | int" = "M50",
                   stop_time: float | None = None, output_interval: float = 1e-3, **kw) -> np.ndarray:
    """fmpy ``simulate_fmu`` of ``fmu`` with ``pulse`` as its seat input; returns fmpy's result."""
    from fmpy import simulate_fmu

    p = parse_pulse(pulse)
    stop = p.duration + RUN_TAIL if stop_time is None else stop_time
    output = kw.pop("output", OUTPUTS)
    return simulate_fmu(str(fmu), start_time=0.0, stop_time=stop, output_interval=output_interval,
                        input=input_signal(p, stop, output_interval), output=output,
                        start_values={"subject": get_subject(subject).code, **kw.pop("start_values", {})},
                        **kw)
