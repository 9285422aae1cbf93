"""The pythonfmu backend of every FMU of the project: variables registered from a table, FMI calls
forwarded to an ``FmuMachine`` (``machine.py``) under its guard, logging, FMU state.

An FMU's entry script (written by ``build/fmu_build.py`` from its one template) only subclasses
``GuardedSlave`` with its own class name (the modelIdentifier) and its ``core_class``. No Numba here
or in the entry scripts: Numba kernels defined in an entry script segfault the host at
fmi2Instantiate.

Statuses. pythonfmu 0.7 turns every Python exception into fmi2Fatal (``handle_py_exception`` in its
PySlaveInstance.cpp throws ``fatal_error``; the only non-fatal failure it knows is ``do_step``
returning False, which cppfmu's fmi2DoStep reports as fmi2Discard), so fmi2Error is out of reach of
this backend. So:

- a bad parameter at ``exit_initialization_mode`` and a state blob that ``set_fmu_state`` rejects
  raise: the host sees fmi2Fatal, with the reason in the log;
- bad input, a range error or an out-of-order ``do_step`` makes ``do_step`` return False:
  fmi2Discard, with the reason in the log;
- every other call that cannot be honoured (a set of an output or of a parameter after
  initialisation, calls out of order) is logged as an error and ignored: fmi2OK.

A fatal status used to crash the host later (at the next fatal status, or in a garbage collection
after fmi2FreeInstance): ``handle_py_exception`` calls ``cleanPyObject``, which releases the slave
class, the instance and its log queue without forgetting them, and ``~PySlaveInstance`` releases
them again. ``_fatal_safe`` gives each one extra reference before an exception leaves a method
pythonfmu called, so the counts come out right and any number of fatal statuses is harmless.

pythonfmu forwards log messages only when the host turned logging on (fmpy: ``debug_logging=True``).
The native backend has none of these limits.
"""
from __future__ import annotations

import ctypes
import functools

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

from ..version import __version__
from .hosts import release_pythonfmu_state

_TYPES = {"Real": Real, "Integer": Integer, "Boolean": Boolean}
_LEVELS = {"info": Fmi2Status.ok, "warning": Fmi2Status.warning, "error": Fmi2Status.error,
           "discard": Fmi2Status.discard}


def _keep_alive_through_fatal(slave: Fmi2Slave) -> None:
    """One more reference to what pythonfmu 0.7 releases twice after a fatal status (its slave
    class, the instance and the log queue: ``cleanPyObject`` in ``handle_py_exception``, then again
    in ``~PySlaveInstance``)."""
    for obj in (type(slave), slave, slave.log_queue):
        ctypes.pythonapi.Py_IncRef(ctypes.py_object(obj))


def _fatal_safe(method):
    """``method`` of a slave, made safe to fail with an exception (pythonfmu: fmi2Fatal)."""
    @functools.wraps(method)
    def call(self, *args, **kwargs):
        try:
            return method(self, *args, **kwargs)
        except BaseException:
            _keep_alive_through_fatal(self)
            raise
    return call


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
    @_fatal_safe
    def setup_experiment(self, start_time: float, stop_time: float | None = None,
                         tolerance: float | None = None) -> None:
        self.core.guard("setup_experiment", lambda: self.core.setup(start_time))

    @_fatal_safe
    def enter_initialization_mode(self) -> None:
        self.core.guard("enter_initialization_mode", self.core.enter_initialization)

    @_fatal_safe
    def exit_initialization_mode(self) -> None:
        self._fail_on_error("exit_initialization_mode", self.core.exit_initialization)

    @_fatal_safe
    def do_step(self, current_time: float, step_size: float) -> bool:
        return bool(self.core.guard("do_step", lambda: self.core.do_step(current_time, step_size),
                                    default=False))

    @_fatal_safe
    def terminate(self) -> None:
        self.core.guard("terminate", self.core.terminate)

    # -- FMU state (canGetAndSetFMUstate, canSerializeFMUstate) ---------------------------------
    @_fatal_safe
    def _get_fmu_state(self):
        return self.core.guard("get_fmu_state", self.core.get_state, default={})

    @_fatal_safe
    def _set_fmu_state(self, state: object):
        self._fail_on_error("set_fmu_state", lambda: self.core.set_state(state))

    def _fail_on_error(self, what: str, fn) -> None:
        """``fn()``; an error is logged and raised, which pythonfmu reports as fmi2Fatal."""
        ok = object()
        if self.core.guard(what, lambda: (fn(), ok)[1]) is not ok:
            raise RuntimeError(f"{what} failed: see the error logged before")

    # pythonfmu's own accessors raise for an unknown value reference (fmi2Fatal): made safe too
    get_real = _fatal_safe(Fmi2Slave.get_real)
    get_integer = _fatal_safe(Fmi2Slave.get_integer)
    get_boolean = _fatal_safe(Fmi2Slave.get_boolean)
    get_string = _fatal_safe(Fmi2Slave.get_string)
    set_real = _fatal_safe(Fmi2Slave.set_real)
    set_integer = _fatal_safe(Fmi2Slave.set_integer)
    set_boolean = _fatal_safe(Fmi2Slave.set_boolean)
    set_string = _fatal_safe(Fmi2Slave.set_string)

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
