"""The pythonfmu backend of every FMU of the project: variables registered from a table, FMI calls
forwarded to an ``FmuMachine`` (``machine.py``) under its guard, logging, FMU state.

An FMU's entry script (written by ``build/fmu_build.py`` from its one template) only subclasses
``GuardedSlave`` with its own class name (the modelIdentifier) and its ``core_class``. No Numba here
or in the entry scripts: Numba kernels defined in an entry script segfault the host at
fmi2Instantiate.

Robustness: no Python exception may leave these methods (pythonfmu turns one into fmi2Fatal and
frees the instance). Bad input or an out-of-order call is logged and ``do_step`` returns False,
which the host sees as fmi2Discard.
"""
from __future__ import annotations

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

from ..version import __version__
from .hosts import release_pythonfmu_state

_TYPES = {"Real": Real, "Integer": Integer, "Boolean": Boolean}
_LEVELS = {"info": Fmi2Status.ok, "warning": Fmi2Status.warning, "error": Fmi2Status.error,
           "discard": Fmi2Status.discard}


class GuardedSlave(Fmi2Slave):
    """Base of the project's FMUs. Subclasses set ``core_class`` (an ``FmuMachine``)."""

    core_class = None

    author = "lumbar-fmu developers"
    license = "see the lumbar-fmu project"
    version = __version__

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.core = self.core_class(self._log)
        for var in self.core.variables.values():
            self._register(var)
        try:  # pythonfmu 0.7 double free at host exit: see lumbar_fmu.hosts
            release_pythonfmu_state(kwargs.get("resources"), self.modelName)
        except Exception:
            pass

    # -- variables -------------------------------------------------------------------------------
    def _register(self, var: object):
        cls = _TYPES[var.type]
        name = var.name
        setter = None
        if var.causality in ("input", "parameter"):
            setter = (lambda value, n=name: self.core.set(n, value))
        kw = dict(causality=getattr(Fmi2Causality, var.causality),
                  variability=getattr(Fmi2Variability, var.variability), description=var.description,
                  getter=(lambda n=name: self.core.get(n)), setter=setter)
        if var.start is not None:
            kw["start"] = var.start
        self.register_variable(cls(name, **kw), nested=False)

    def _log(self, msg: str, level: str = "info"):
        try:
            self.log(msg, _LEVELS[level])
        except Exception:
            pass

    # -- FMI calls ------------------------------------------------------------------------------
    def setup_experiment(self, start_time: float, stop_time: float | None = None,
                         tolerance: float | None = None) -> None:
        self.core.guard("setup_experiment", lambda: self.core.setup(start_time))

    def enter_initialization_mode(self) -> None:
        self.core.guard("enter_initialization_mode", self.core.enter_initialization)

    def exit_initialization_mode(self) -> None:
        self.core.guard("exit_initialization_mode", self.core.exit_initialization)

    def do_step(self, current_time: float, step_size: float) -> bool:
        return bool(self.core.guard("do_step", lambda: self.core.do_step(current_time, step_size),
                                    default=False))

    def terminate(self) -> None:
        self.core.guard("terminate", self.core.terminate)

    # -- FMU state (canGetAndSetFMUstate, canSerializeFMUstate) ---------------------------------
    def _get_fmu_state(self):
        return self.core.guard("get_fmu_state", self.core.get_state, default={})

    def _set_fmu_state(self, state: object):
        self.core.guard("set_fmu_state", lambda: self.core.set_state(state))

    # pythonfmu calls these two on the class, not on an instance
    @classmethod
    def _fmu_state_to_bytes(cls, state: object) -> bytes:
        try:
            return cls.core_class.state_to_bytes(state)
        except Exception:
            return b""

    @classmethod
    def _fmu_state_from_bytes(cls, data: bytes) -> dict:
        try:
            return cls.core_class.state_from_bytes(data)
        except Exception:
            return {}
