"""The FMI 2.0 co-simulation call order and variable access shared by every FMU of the project.

An FMU's behaviour (``OccupantFmuCore``, ``seats.fmu_slave.SeatFmuCore``) subclasses ``FmuMachine``
and supplies its numerics: ``_check_params``, ``_build``, ``_output_getters``, ``_step``,
``_time`` and ``_ready_message``. Every call goes through ``guard``: an exception is logged as an
FMI error and turned into a safe return value, so the host process never sees a Python exception.

Call order: instantiated -> (setup_experiment) -> initialization mode -> step mode -> terminated.
Parameters may be set before ``exit_initialization_mode``; inputs at any time; ``do_step`` only in
step mode and only from the FMU's current time.
"""
from __future__ import annotations

import math


class FmuCallError(RuntimeError):
    """An FMI call that cannot be honoured (wrong order, bad value); logged, never raised to the host."""


class FmuMachine:
    """Mode, parameters and inputs of one FMU instance. ``log(msg, level)`` reports to the host."""

    #: largest communication step accepted (s)
    MAX_STEP = 10.0

    def __init__(self, log, variables):
        self._log = log
        self.variables = {v.name: v for v in variables}
        self.values = {v.name: v.start for v in self.variables.values()
                       if v.causality in ("input", "parameter")}
        self.mode = "instantiated"
        self.t0 = 0.0
        self._getters = {}

    # -- to supply ------------------------------------------------------------------------------
    def _check_params(self) -> None:
        """Raise FmuCallError naming the first parameter outside its accepted range."""

    def _build(self) -> None:
        """(Re)build the numerics from ``self.values``; then call ``self._bind()``."""
        raise NotImplementedError

    def _output_getters(self) -> dict:
        raise NotImplementedError

    def _time(self) -> float:
        """Time since the start of the experiment (s)."""
        raise NotImplementedError

    def _step(self, step_size: float) -> None:
        raise NotImplementedError

    def _ready_message(self) -> str:
        return "ready"

    # -- plumbing -------------------------------------------------------------------------------
    def guard(self, what: str, fn, default=None):
        try:
            return fn()
        except FmuCallError as exc:
            self._log(f"{what}: {exc}", "error")
        except Exception as exc:  # noqa: BLE001 - nothing may escape into the host
            self._log(f"{what}: unexpected {type(exc).__name__}: {exc}", "error")
        return default

    def _bind(self) -> None:
        g = self._output_getters()
        for name in self.values:
            g[name] = (lambda n=name: self.values[n])
        self._getters = g

    def get(self, name: str):
        try:
            return self._getters[name]()
        except Exception as exc:  # noqa: BLE001
            self._log(f"get {name}: {type(exc).__name__}: {exc}", "error")
            var = self.variables.get(name)
            return False if var is not None and var.type == "Boolean" else float("nan")

    def set(self, name: str, value) -> None:
        var = self.variables.get(name)
        if var is None:
            self._log(f"set {name}: no such variable", "error")
            return
        if var.causality == "parameter" and self.mode not in ("instantiated", "initialization"):
            self._log(f"set {name}: parameters are fixed after initialisation (mode {self.mode}); "
                      "the value is ignored", "error")
            return
        self.values[name] = value

    def finite_input(self, name: str, limit: float) -> float:
        """The input ``name`` as a float, or FmuCallError if NaN, infinite or beyond ``limit``."""
        a = float(self.values[name])
        var = self.variables[name]
        if not math.isfinite(a):
            raise FmuCallError(f"input {name} = {a!r}: NaN or infinite; inputs must be finite")
        if abs(a) > limit:
            raise FmuCallError(f"input {name} = {a:.4g} {var.unit} is beyond the accepted "
                               f"+-{limit:.4g} {var.unit}")
        return a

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
        if not (math.isfinite(step_size) and 0.0 < step_size <= self.MAX_STEP):
            raise FmuCallError(f"communication step {step_size!r} s outside the accepted range "
                               f"0-{self.MAX_STEP:g} s")
        self._step(step_size)
        return True

    def terminate(self) -> None:
        self.mode = "terminated"
