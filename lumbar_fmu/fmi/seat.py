"""The seat FMUs' behaviour, independent of any FMI backend: parameters, stepping and state.

One class per seat kind (``seat_core(kind)``), each the core of one seat FMU; the call order, the
guard and the FMU state are ``machine.FmuMachine``'s, the numerics ``seats.alone.SeatAlone``'s.
"""
from __future__ import annotations

from collections.abc import Callable
from functools import cache

import numpy as np

from seats.alone import NO, NY, O_BOTTOM, O_EABS, O_FEL, O_PAN_AZ, O_S, O_STROKE, O_V, SeatAlone
from seats.parameters import PARAMETERS, SeatError

from ..errors import FmuCallError
from .machine import FmuMachine
from .variables import MODEL_IDENTIFIERS, SEAT_LOADING, seat_variables


class SeatFmuCore(FmuMachine):
    """State machine and numerics of one seat FMU; subclasses fix ``kind`` (``seat_core``)."""

    kind = "rigid"
    ARRAY_SIZES = {"y": NY, "out": NO}

    def __init__(self, log: Callable[[str, str], None]):
        super().__init__(log, seat_variables(self.kind))
        self.seat = None
        self._last_fz = None  # (time, occupant.Fz) at the previous step
        self._build()

    def _params(self) -> tuple:
        names = [p.name for p in PARAMETERS[self.kind]] + list(SEAT_LOADING)
        return tuple(float(self.values[n]) for n in names)

    def _make(self) -> None:
        params = {q.name: float(self.values[q.name]) for q in PARAMETERS[self.kind]}
        try:
            self.seat = SeatAlone(self.kind, params, preload=float(self.values["occupant_static_load"]),
                                  payload=float(self.values["payload_mass"]),
                                  gravity=float(self.values["gravity"]))
        except (SeatError, ValueError) as exc:
            raise FmuCallError(str(exc)) from None
        self._last_fz = None

    def _reset(self) -> None:
        self.seat.reset()
        self._last_fz = None

    def _output_getters(self) -> dict:
        out = self.seat.out
        g = {"seat.az": lambda: out[O_PAN_AZ], "seat.vz": lambda: out[O_V], "seat.z": lambda: out[O_S],
             "seat.force": lambda: out[O_FEL], "stroke_used": lambda: out[O_STROKE],
             "energy_absorbed": lambda: out[O_EABS], "bottomed": lambda: bool(out[O_BOTTOM] > 0.5)}
        return {k: f for k, f in g.items() if k in self.variables}

    def _time(self) -> float:
        return self.seat.t

    def _ready_message(self) -> str:
        return (f"{self.model_identifier} ready: static pan displacement {self.seat.s0 * 1e3:.2f} mm "
                f"under {self.seat.preload:.1f} N occupant load and {self.seat.payload:g} kg payload, "
                f"internal step {self.seat.dt * 1e6:.0f} us")

    def _step(self, step_size: float) -> None:
        az = self.input_acceleration("floor.az")
        fz = self.input_value("occupant.Fz")
        now = self.t0 + self.seat.t
        rate = 0.0
        if self._last_fz is None:
            pre = self.seat.preload
            if abs(fz - pre) > max(0.05 * pre, 10.0):
                self._log(f"the occupant pushes {fz:.1f} N on the pan at the first step but the seat was "
                          f"settled under occupant_static_load = {pre:.1f} N: set it to the occupant's "
                          "static seat.Fz to start without a transient", "warning")
        elif bool(self.values["extrapolate_occupant_force"]):
            rate = (fz - self._last_fz[1]) / max(self.seat.t - self._last_fz[0], 1e-12)
        self._last_fz = (self.seat.t, fz)
        status = self.seat.advance_hold(step_size, az, fz, rate)
        if status:
            self.mode = "error"
            raise FmuCallError(f"the seat state stopped being finite {status} internal steps into the "
                               f"step from t = {now:.6g} s; restore a saved FMU state to go on")

    def _snapshot(self) -> tuple[dict, dict[str, np.ndarray]]:
        return ({"t": self.seat.t, "last_fz": self._last_fz},
                {"y": self.seat.y.copy(), "out": self.seat.out.copy()})

    def _restore(self, meta: dict, arrays: dict[str, np.ndarray]) -> None:
        self.seat.y[:] = arrays["y"]
        self.seat.out[:] = arrays["out"]
        self.seat.t = float(meta["t"])
        self._last_fz = None if meta["last_fz"] is None else tuple(meta["last_fz"])


@cache
def seat_core(kind: str) -> type[SeatFmuCore]:
    """The core class of the seat FMU of ``kind`` (its modelIdentifier names its states)."""
    return type(f"{MODEL_IDENTIFIERS[kind]}Core", (SeatFmuCore,),
                {"kind": kind, "model_identifier": MODEL_IDENTIFIERS[kind], "__module__": __name__})
