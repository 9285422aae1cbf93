"""The seat FMUs' behaviour, independent of pythonfmu: parameters, stepping and state.

One class serves the four seat FMUs (``build/seat_*_fmu.py``); each entry script fixes the kind.
The call order and the guard are ``lumbar_fmu.fmi_machine.FmuMachine``'s.
"""
from __future__ import annotations

import base64
import json

import numpy as np

from lumbar_fmu import constants as C
from lumbar_fmu.fmi_machine import FmuCallError, FmuMachine

from .alone import O_BOTTOM, O_EABS, O_FEL, O_PAN_AZ, O_S, O_STROKE, O_V, SeatAlone
from .interface import MAX_OCCUPANT_FORCE, MODEL_IDENTIFIERS, seat_variables
from .parameters import PARAMETERS, SeatError


class SeatFmuCore(FmuMachine):
    """State machine and numerics of one seat FMU (``kind``: rigid, cushion, stroking, suspension)."""

    def __init__(self, kind: str, log):
        super().__init__(log, seat_variables(kind))
        self.kind = kind
        self.seat = None
        self._built_for = None
        self._last_fz = None  # (time, occupant.Fz) at the previous step
        self._build()

    def _params(self) -> tuple:
        names = [p.name for p in PARAMETERS[self.kind]] + ["occupant_static_load", "payload_mass",
                                                           "gravity"]
        return tuple(float(self.values[n]) for n in names)

    def _check_params(self) -> None:
        for name in [p.name for p in PARAMETERS[self.kind]] + ["occupant_static_load", "payload_mass",
                                                               "gravity"]:
            var = self.variables[name]
            value = float(self.values[name])
            if not (np.isfinite(value) and var.min <= value <= var.max):
                u = "" if var.unit == "1" else f" {var.unit}"
                raise FmuCallError(f"parameter {name} = {value!r}{u} outside the accepted range "
                                   f"{var.min:g}-{var.max:g}{u}")

    def _build(self) -> None:
        p = self._params()
        self._last_fz = None
        if p == self._built_for and self.seat is not None:
            self.seat.reset()
            return
        params = {q.name: float(self.values[q.name]) for q in PARAMETERS[self.kind]}
        try:
            self.seat = SeatAlone(self.kind, params, preload=float(self.values["occupant_static_load"]),
                                  payload=float(self.values["payload_mass"]),
                                  gravity=float(self.values["gravity"]))
        except (SeatError, ValueError) as exc:
            raise FmuCallError(str(exc)) from None
        self._built_for = p
        self._bind()

    def _output_getters(self) -> dict:
        out = self.seat.out
        g = {"seat.az": lambda: out[O_PAN_AZ], "seat.vz": lambda: out[O_V], "seat.z": lambda: out[O_S],
             "seat.force": lambda: out[O_FEL], "stroke_used": lambda: out[O_STROKE],
             "energy_absorbed": lambda: out[O_EABS], "bottomed": lambda: bool(out[O_BOTTOM] > 0.5)}
        return {k: f for k, f in g.items() if k in self.variables}

    def _time(self) -> float:
        return self.seat.t

    def _ready_message(self) -> str:
        return (f"{MODEL_IDENTIFIERS[self.kind]} ready: static pan displacement {self.seat.s0 * 1e3:.2f} mm "
                f"under {self.seat.preload:.1f} N occupant load and {self.seat.payload:g} kg payload, "
                f"internal step {self.seat.dt * 1e6:.0f} us")

    def _step(self, step_size: float) -> None:
        az = self.finite_input("floor.az", C.MAX_SEAT_ACCELERATION)
        fz = self.finite_input("occupant.Fz", MAX_OCCUPANT_FORCE)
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

    # -- state ----------------------------------------------------------------------------------
    def get_state(self) -> dict:
        return {"y": self.seat.y.copy(), "out": self.seat.out.copy(), "t": self.seat.t,
                "values": dict(self.values), "mode": self.mode, "t0": self.t0,
                "built_for": self._built_for, "last_fz": self._last_fz}

    def set_state(self, state: dict) -> None:
        if not isinstance(state, dict) or "y" not in state:
            raise FmuCallError("set_fmu_state: not a state of this FMU")
        self.values.update(state["values"])
        if tuple(state["built_for"]) != self._built_for:
            self._built_for = None
            self._build()
        self.seat.y[:] = state["y"]
        self.seat.out[:] = state["out"]
        self.seat.t = state["t"]
        self.mode = state["mode"]
        self.t0 = state["t0"]
        self._last_fz = None if state["last_fz"] is None else tuple(state["last_fz"])

    @staticmethod
    def state_to_bytes(state: dict) -> bytes:
        d = dict(state)
        for k in ("y", "out"):
            d[k] = base64.b64encode(np.asarray(state[k], "<f8").tobytes()).decode("ascii")
        d["built_for"] = list(d["built_for"])
        return json.dumps(d).encode("utf-8")

    @staticmethod
    def state_from_bytes(data: bytes) -> dict:
        d = json.loads(bytes(data).decode("utf-8"))
        for k in ("y", "out"):
            d[k] = np.frombuffer(base64.b64decode(d[k]), "<f8").copy()
        d["built_for"] = tuple(d["built_for"])
        return d
