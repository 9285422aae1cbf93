"""The pythonfmu backend of every FMU of the project: variables registered from a table, FMI calls
forwarded to an ``FmuMachine`` (``machine.py``) under its guard, logging, FMU state.

An FMU's entry script (written by ``build/fmu_build.py`` from its one template) only subclasses
``GuardedSlave`` with its own class name (the modelIdentifier) and its ``core_class``. No Numba here
or in the entry scripts: Numba kernels defined in an entry script segfault the host at
fmi2Instantiate.

Statuses. pythonfmu 0.7 turns every Python exception into fmi2Fatal (``handle_py_exception`` in its
PySlaveInstance.cpp throws ``fatal_error``), so fmi2Error is out of reach of this backend, and a host
that goes on calling after several fatal statuses can crash in pythonfmu's C++ layer. So:

- a bad parameter at ``exit_initialization_mode`` and a state blob that ``set_fmu_state`` rejects
  raise: the host sees fmi2Fatal, with the reason in the log, and the instance is done; only the
  first time, since pythonfmu's C++ layer crashes the host on a second fatal status of an instance
  (seen here: SIGSEGV); later failures are logged and ignored;
- bad input or an out-of-order ``do_step`` makes ``do_step`` return False: fmi2Discard;
- every other call that cannot be honoured (a set of an output or of a parameter after
  initialisation, calls out of order) is logged as an error and ignored: fmi2OK.

pythonfmu forwards log messages only when the host turned logging on (fmpy: ``debug_logging=True``).
The native backend has none of these limits.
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
        self._fatal_reported = False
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
        # outputs get a setter too: pythonfmu would raise (fmi2Fatal) for a set without one, and
        # crashes after a few; the core logs the refusal instead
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
        self._fail_on_error("exit_initialization_mode", self.core.exit_initialization)

    def do_step(self, current_time: float, step_size: float) -> bool:
        return bool(self.core.guard("do_step", lambda: self.core.do_step(current_time, step_size),
                                    default=False))

    def terminate(self) -> None:
        self.core.guard("terminate", self.core.terminate)

    # -- FMU state (canGetAndSetFMUstate, canSerializeFMUstate) ---------------------------------
    def _get_fmu_state(self):
        return self.core.guard("get_fmu_state", self.core.get_state, default={})

    def _set_fmu_state(self, state: object):
        self._fail_on_error("set_fmu_state", lambda: self.core.set_state(state))

    def _fail_on_error(self, what: str, fn) -> None:
        """``fn()``; an error is logged and, the first time in this instance, raised, which
        pythonfmu reports as fmi2Fatal."""
        ok = object()
        if self.core.guard(what, lambda: (fn(), ok)[1]) is not ok and not self._fatal_reported:
            self._fatal_reported = True
            raise RuntimeError(f"{what} failed: see the error logged before")

    # pythonfmu calls these two on the class, not on an instance
    @classmethod
    def _fmu_state_to_bytes(cls, state: object) -> bytes:
        try:
            return cls.core_class.state_to_bytes(state)
        except Exception:  # never raise into the host; an empty blob fails to restore, with a reason
            return b""

    @classmethod
    def _fmu_state_from_bytes(cls, data: bytes) -> dict:
        try:
            return cls.core_class.state_from_bytes(data)
        except Exception as exc:  # set_fmu_state then reports why
            return {"rejected": str(exc)}
