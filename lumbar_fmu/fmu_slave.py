"""LumbarSpine.fmu's behaviour, independent of pythonfmu: its parameters, stepping and state.

``build/lumbar_spine_fmu.py`` (the pythonfmu entry script) forwards every FMI call here through
``pythonfmu_slave.GuardedSlave``; the call order and the guard are ``fmi_machine.FmuMachine``'s.
"""
from __future__ import annotations

import base64
import json
import math

import numpy as np

from . import constants as C
from .core import CoreState, Simulation
from .fmi_machine import FmuCallError, FmuMachine
from .interface import MUSCLE_GROUPS, lumbar_spine_variables
from .layout import (
    GROUPS, OUT_IAP, OUT_MUSCLE,
    J_L5S1, J_T12L1, JOINT_NAMES, NJ, OUT_FX, OUT_FZ, OUT_MY, OUT_PELVIS_AZ, OUT_SEAT_FZ,
    OUT_TORSO_AZ, TR_DRI_XMAX, TR_MAX_COMPRESSION, TR_PEAK_FZ,
)
from .options import Occupant
from .risk import driz_from_peak
from .subjects import SUBJECT_CODES

_CODES = {v: k for k, v in SUBJECT_CODES.items()}
ACTIVATION_CODES = {0: "none", 1: "relaxed", 2: "tensed", 3: "custom"}


def _output_getters(core: "OccupantFmuCore") -> dict:
    """Closures reading each output straight from the simulation's state arrays (which stay the same
    objects for the life of a model: state restores copy into them)."""
    st = core.sim.state
    out, track = st.out, st.track
    g = {}
    for j, name in enumerate(JOINT_NAMES):
        g[f"{name}.Fz"] = (lambda i=OUT_FZ + j: out[i])
        g[f"{name}.Fx"] = (lambda i=OUT_FX + j: out[i])
        g[f"{name}.My"] = (lambda i=OUT_MY + j: out[i])
    g["T12L1.Fz_peak"] = lambda: track[TR_PEAK_FZ + J_T12L1]
    g["risk.T12L1"] = core.risk
    g["DRIz"] = lambda: driz_from_peak(track[TR_DRI_XMAX])
    g["lumbar_load_peak"] = lambda: track[TR_PEAK_FZ + J_L5S1]
    g["iap.p"] = lambda: out[OUT_IAP]
    for i, grp in enumerate(GROUPS):
        g[f"muscle.{grp}"] = (lambda i=i: out[OUT_MUSCLE + i])
    g["seat.Fz"] = lambda: out[OUT_SEAT_FZ]
    g["torso.az"] = lambda: out[OUT_TORSO_AZ]
    g["pelvis.az"] = lambda: out[OUT_PELVIS_AZ]
    g["valid"] = core.valid
    return g


class OccupantFmuCore(FmuMachine):
    """State machine and numerics of LumbarSpine.fmu. ``log(msg, level)`` reports to the host."""

    def __init__(self, log):
        super().__init__(log, lumbar_spine_variables())
        self._built_for = None
        self._invalid_reported = False
        self.sim = None
        self._build()

    def _params(self) -> tuple:
        v = self.values
        return (int(v["subject"]), int(v["activation"]), bool(v["muscles"]), bool(v["iap"]),
                bool(v["accelerometer_input"]), float(v["gravity"]),
                tuple(float(v[f"act.{g}"]) for g in MUSCLE_GROUPS))

    def _check_params(self) -> None:
        subject, activation, muscles, _, _, gravity, acts = self._params()
        if subject not in _CODES:
            raise FmuCallError(f"parameter subject = {subject} is not accepted: 1 (M50), 2 (F50), 3 (F85)")
        if activation not in ACTIVATION_CODES:
            raise FmuCallError(f"parameter activation = {activation} is not accepted: "
                               + ", ".join(f"{k} ({n})" for k, n in ACTIVATION_CODES.items()))
        if not muscles and activation != 0:
            raise FmuCallError(f"parameter activation = {activation} ({ACTIVATION_CODES[activation]}) "
                               "needs muscles = true; without the musculature only 0 (none) applies")
        if not (math.isfinite(gravity) and 0.0 <= gravity <= 30.0):
            raise FmuCallError(f"parameter gravity = {gravity!r} m/s2 outside the accepted range 0-30 m/s2")
        for g, a in zip(MUSCLE_GROUPS, acts):
            if not (math.isfinite(a) and 0.0 <= a <= 1.0):
                raise FmuCallError(f"parameter act.{g} = {a!r} outside the accepted range 0-1")

    def _build(self) -> None:
        p = self._params()
        if p == self._built_for and self.sim is not None:
            self.sim.reset()
            return
        subject, activation, muscles, iap, accel, gravity, acts = p
        state = ACTIVATION_CODES[activation] if activation != 3 else list(acts)
        occ = Occupant(_CODES[subject], state, muscles=muscles, iap=iap)
        model = occ.model("seated", gravity=gravity, accelerometer_input=accel)
        self.sim = Simulation(model)
        self._bind()
        self._built_for = p
        self._invalid_reported = False

    def risk(self) -> float:
        f = max(float(self.sim.state.track[TR_PEAK_FZ + J_T12L1]), 0.0) / self.sim.model.subject.risk_force
        return 1.0 - math.exp(-((f / C.RISK_SCALE_M50) ** C.RISK_SHAPE_M50))

    def valid(self) -> bool:
        return self.sim.max_compression() <= C.MAX_JOINT_COMPRESSION

    # -- FmuMachine hooks -------------------------------------------------------------------
    def _output_getters(self) -> dict:
        return _output_getters(self)

    def _time(self) -> float:
        return self.sim.t

    def _ready_message(self) -> str:
        return (f"LumbarSpine ready: subject {self.sim.model.subject.name}, activation "
                f"{ACTIVATION_CODES[int(self.values['activation'])]}, muscles "
                f"{bool(self.values['muscles'])}, iap {bool(self.values['iap'])}, internal step "
                f"{self.sim.dt * 1e6:.0f} us, static T12/L1 {self.get('T12L1.Fz'):.1f} N, IAP "
                f"{self.get('iap.p'):.0f} Pa")

    def _step(self, step_size: float) -> None:
        now = self.t0 + self.sim.t
        az = float(self.values["seat.az"])
        ax = float(self.values["seat.ax"])
        lim = C.MAX_SEAT_ACCELERATION
        for name, a in (("seat.az", az), ("seat.ax", ax)):
            if not math.isfinite(a):
                raise FmuCallError(f"input {name} = {a!r}: NaN or infinite; accelerations must be finite")
        kz = self.sim.kinematic(az)
        for name, a in (("seat.az", kz), ("seat.ax", ax)):
            if abs(a) > lim:
                raise FmuCallError(f"input {name} = {a:.4g} m/s2 (kinematic) is beyond the accepted "
                                   f"{lim:.4g} m/s2 (500 g)")
        status = self.sim.advance_hold(step_size, kz, ax)
        if status:
            self.mode = "error"
            raise FmuCallError(f"the state stopped being finite {status} internal steps into the step "
                               f"from t = {now:.6g} s; restore a saved FMU state (fmi2SetFMUstate) to "
                               "go on from before it")
        if not self._invalid_reported and not self.valid():
            comp = self.sim.state.track[TR_MAX_COMPRESSION:TR_MAX_COMPRESSION + NJ]
            j = int(np.argmax(comp))
            self._log(f"at t = {self.t0 + self.sim.t:.6g} s joint {JOINT_NAMES[j]} is compressed "
                      f"{comp[j] * 1e3:.2f} mm, beyond the {C.MAX_JOINT_COMPRESSION * 1e3:.0f} mm "
                      "valid range of its law: results from here on are extrapolated", "warning")
            self._invalid_reported = True

    # -- state ----------------------------------------------------------------------------------
    def get_state(self) -> dict:
        return {"core": self.sim.get_state(), "values": dict(self.values), "mode": self.mode,
                "t0": self.t0, "built_for": self._built_for, "invalid_reported": self._invalid_reported}

    def set_state(self, state: dict) -> None:
        if not isinstance(state, dict) or "core" not in state:
            raise FmuCallError("set_fmu_state: not a state of this FMU")
        self.values.update(state["values"])
        if tuple(state["built_for"]) != self._built_for:
            self._built_for = None
            self._build()
        self.sim.restore_from(state["core"])
        self.mode = state["mode"]
        self.t0 = state["t0"]
        self._invalid_reported = state["invalid_reported"]

    @staticmethod
    def state_to_bytes(state: dict) -> bytes:
        d = {k: v for k, v in state.items() if k != "core"}
        d["built_for"] = list(d["built_for"][:6]) + [list(d["built_for"][6])]
        d["core"] = base64.b64encode(state["core"].to_bytes()).decode("ascii")
        return json.dumps(d).encode("utf-8")

    @staticmethod
    def state_from_bytes(data: bytes) -> dict:
        d = json.loads(bytes(data).decode("utf-8"))
        bf = d["built_for"]
        d["built_for"] = tuple(bf[:6]) + (tuple(bf[6]),)
        d["core"] = CoreState.from_bytes(base64.b64decode(d["core"]))
        return d
