"""The FMI 2.0 co-simulation call order, variable access and FMU state shared by every FMU of the
project.

An FMU's behaviour (``occupant.OccupantFmuCore``, ``seat.SeatFmuCore``) subclasses ``FmuMachine``
and supplies its numerics: ``_build``, ``_output_getters``, ``_step``, ``_time``, ``_snapshot``,
``_restore`` and ``_ready_message`` (and, beyond the variable table's ranges, ``_check_params``).
Every call goes through ``guard``: an exception is logged as an FMI error and turned into a safe
return value, so the host process never sees a Python exception.

Call order: instantiated -> (setup_experiment) -> initialization mode -> step mode -> terminated.
Parameters may be set before ``exit_initialization_mode``; inputs at any time; ``do_step`` only in
step mode and only from the FMU's current time.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable
import json
import math

import numpy as np

from .. import checks
from ..errors import FmuCallError
from . import state_blob

__all__ = ["FmuCallError", "FmuMachine"]


def plain(x: object):
    """``x`` as JSON gives it back (tuples as lists), so saved and current values compare equal."""
    return json.loads(json.dumps(x))


class FmuMachine:
    """Mode, parameters and inputs of one FMU instance. ``log(msg, level)`` reports to the host."""

    #: communication steps accepted (s): shorter than 1 ns is below any time resolution of the model
    MIN_STEP, MAX_STEP = 1e-9, 10.0
    #: the FMU's modelIdentifier (names its serialised states)
    model_identifier = "FMU"
    #: sizes of the arrays of its state (checked when a blob is read)
    ARRAY_SIZES: dict[str, int] = {}

    def __init__(self, log: Callable[[str, str], None], variables: Iterable):
        self._log = log
        self.variables = {v.name: v for v in variables}
        self.values = {v.name: v.start for v in self.variables.values()
                       if v.causality in ("input", "parameter")}
        self.mode = "instantiated"
        self.t0 = 0.0
        self._getters = {}
        self._built_for = None

    # -- to supply ------------------------------------------------------------------------------
    def _params(self) -> tuple:
        """The parameter values the numerics are built from."""
        return tuple(self.values[n] for n, v in self.variables.items() if v.causality == "parameter")

    def _check_params(self) -> None:
        """Raise FmuCallError naming the first parameter outside its accepted range (the table's)."""
        for name, var in self.variables.items():
            if var.causality == "parameter" and var.min is not None and var.max is not None:
                checks.in_range(f"parameter {name}", self.values[name], var.min, var.max, var.unit or "",
                                error=FmuCallError)

    def _make(self) -> None:
        """Build the numerics from ``self.values``."""
        raise NotImplementedError

    def _reset(self) -> None:
        """Bring the numerics back to t = 0 (parameters unchanged)."""
        raise NotImplementedError

    def _build(self) -> None:
        """Build the numerics for the current parameters, or only reset them when the parameters
        are those of the last build."""
        p = plain(self._params())
        if p == self._built_for:
            self._reset()
            return
        self._make()
        self._built_for = p
        self._bind()

    def _output_getters(self) -> dict:
        raise NotImplementedError

    def _time(self) -> float:
        """Time since the start of the experiment (s)."""
        raise NotImplementedError

    def _step(self, step_size: float) -> None:
        raise NotImplementedError

    def _snapshot(self) -> tuple[dict, dict[str, np.ndarray]]:
        """The numerics' state: JSON-able scalars and float64 arrays (copies)."""
        raise NotImplementedError

    def _restore(self, meta: dict, arrays: dict[str, np.ndarray]) -> None:
        raise NotImplementedError

    def _ready_message(self) -> str:
        return "ready"

    # -- plumbing -------------------------------------------------------------------------------
    def guard(self, what: str, fn: Callable, default: object = None) -> object:
        """``fn()``, or ``default`` with the error logged: nothing escapes into the host."""
        try:
            return fn()
        except FmuCallError as exc:
            self._log(f"{what}: {exc}", "error")
        except Exception as exc:
            self._log(f"{what}: unexpected {type(exc).__name__}: {exc}", "error")
        return default

    def _bind(self) -> None:
        g = self._output_getters()
        for name in self.values:
            g[name] = (lambda n=name: self.values[n])
        self._getters = g

    def get(self, name: str) -> object:
        """The current value of variable ``name`` (NaN, or false, with an error logged if it fails)."""
        try:
            return self._getters[name]()
        except Exception as exc:
            self._log(f"get {name}: {type(exc).__name__}: {exc}", "error")
            var = self.variables.get(name)
            return False if var is not None and var.type == "Boolean" else float("nan")

    def set(self, name: str, value: object) -> None:
        """Set an input (any time) or a parameter (before initialisation ends)."""
        var = self.variables.get(name)
        if var is None:
            self._log(f"set {name}: no such variable", "error")
            return
        if var.causality not in ("input", "parameter"):
            self._log(f"set {name}: an {var.causality} cannot be set; the value is ignored", "error")
            return
        if var.causality == "parameter" and self.mode not in ("instantiated", "initialization"):
            self._log(f"set {name}: parameters are fixed after initialisation (mode {self.mode}); "
                      "the value is ignored", "error")
            return
        self.values[name] = value

    def input_acceleration(self, name: str, kinematic: Callable[[float], float] | None = None) -> float:
        """The acceleration input ``name`` (m/s^2) as a float, made kinematic by ``kinematic``;
        FmuCallError if NaN, infinite or beyond 500 g."""
        a = checks.acceleration(f"input {name}", self.values[name], error=FmuCallError) \
            if kinematic is None else float(self.values[name])
        if kinematic is not None:
            if not math.isfinite(a):
                checks.acceleration(f"input {name}", a, error=FmuCallError)
            a = checks.acceleration(f"input {name} (kinematic)", kinematic(a), error=FmuCallError)
        return a

    def input_value(self, name: str) -> float:
        """The input ``name`` as a float within its table range; FmuCallError otherwise."""
        var = self.variables[name]
        return checks.in_range(f"input {name}", self.values[name], var.min, var.max, var.unit or "",
                               error=FmuCallError)

    # -- FMI calls ------------------------------------------------------------------------------
    def setup(self, start_time: float) -> None:
        if self.mode != "instantiated":
            raise FmuCallError(f"setup_experiment called in mode {self.mode}; it belongs before "
                               "initialisation")
        if not math.isfinite(start_time):
            raise FmuCallError(f"start time {start_time!r} is not finite")
        self.t0 = float(start_time)

    def enter_initialization(self) -> None:
        if self.mode != "instantiated":
            raise FmuCallError(f"enter_initialization_mode called in mode {self.mode}")
        self.mode = "initialization"

    def exit_initialization(self) -> None:
        if self.mode != "initialization":
            raise FmuCallError(f"exit_initialization_mode called in mode {self.mode}; call "
                               "enter_initialization_mode first")
        try:
            self._check_params()
            self._build()
        except FmuCallError:
            self.mode = "error"
            raise
        self.mode = "step"
        self._log(self._ready_message(), "info")

    def do_step(self, current_time: float, step_size: float) -> bool:
        if self.mode != "step":
            why = ("initialisation failed (see the error above)" if self.mode == "error"
                   else f"the FMU is in mode {self.mode}; call exit_initialization_mode first")
            raise FmuCallError(f"do_step refused: {why}")
        now = self.t0 + self._time()
        if not (math.isfinite(current_time) and abs(current_time - now) <= 1e-9 * max(1.0, abs(now))):
            raise FmuCallError(f"do_step from t = {current_time!r} s but the FMU is at t = {now:.9g} s; "
                               "steps must follow each other (roll back with fmi2SetFMUstate)")
        if not (math.isfinite(step_size) and self.MIN_STEP <= step_size <= self.MAX_STEP):
            raise FmuCallError(f"communication step {step_size!r} s outside the accepted range "
                               f"{self.MIN_STEP:g} to {self.MAX_STEP:g} s")
        self._step(step_size)
        return True

    def terminate(self) -> None:
        self.mode = "terminated"

    # -- FMU state (get/set/serialise) ------------------------------------------------------------
    def get_state(self) -> dict:
        """A snapshot of the instance: mode, time origin, values and the numerics' state."""
        meta, arrays = self._snapshot()
        return {"meta": {"values": plain(self.values), "mode": self.mode, "t0": self.t0,
                         "built_for": self._built_for, "numerics": meta}, "arrays": arrays}

    def set_state(self, state: dict) -> None:
        """Restore a snapshot of ``get_state`` (or of ``state_from_bytes``)."""
        if isinstance(state, dict) and "rejected" in state:
            raise FmuCallError(f"the serialised state was rejected: {state['rejected']}")
        if not isinstance(state, dict) or "meta" not in state or "arrays" not in state:
            raise FmuCallError("not a state of this FMU")
        meta = state["meta"]
        self.values.update(meta["values"])
        if meta["built_for"] != self._built_for:
            self._build()
        self._restore(meta["numerics"], {k: np.array(a, dtype=float) for k, a in state["arrays"].items()})
        self.mode = meta["mode"]
        self.t0 = float(meta["t0"])

    @classmethod
    def state_to_bytes(cls, state: dict) -> bytes:
        """The serialised form of a ``get_state`` snapshot."""
        return state_blob.pack(cls.model_identifier, state["meta"], state["arrays"])

    @classmethod
    def state_from_bytes(cls, data: bytes) -> dict:
        """A snapshot from its serialised form; FmuCallError for bytes that are not one."""
        meta, arrays = state_blob.unpack(cls.model_identifier, data, cls.ARRAY_SIZES)
        for key in ("values", "mode", "t0", "built_for", "numerics"):
            if key not in meta:
                raise FmuCallError(f"serialised state: field {key!r} missing")
        return {"meta": meta, "arrays": arrays}
