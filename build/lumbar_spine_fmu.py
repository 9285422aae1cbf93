"""FMU entry script of LumbarSpine.fmu (pythonfmu 0.7, FMI 2.0 co-simulation).

Thin on purpose: the model, its Numba kernels and its variable table live in the ``lumbar_fmu``
package (Numba kernels defined here would segfault the host at fmi2Instantiate). The FMU carries a
copy of the package in its resources; an installed ``lumbar_fmu`` of the same version is preferred,
so its Numba cache is reused and a new process does not recompile.

Robustness: no Python exception may leave these methods (pythonfmu turns one into fmi2Fatal and
frees the instance). Bad input or an out-of-order call is logged and ``do_step`` returns False,
which the host sees as fmi2Discard.
"""
import os
import sys

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status


def _import_package():
    """Import lumbar_fmu: the installed one if its version matches the bundled copy, else the copy."""
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        with open(os.path.join(here, "lumbar_fmu", "VERSION"), encoding="utf-8") as f:
            bundled = f.read().strip()
    except OSError:
        bundled = None
    saved = list(sys.path)
    try:
        sys.path[:] = [p for p in sys.path if os.path.abspath(p or ".") != here]
        import lumbar_fmu  # noqa: F401

        if bundled is None or getattr(lumbar_fmu, "__version__", None) == bundled:
            return lumbar_fmu, "installed"
    except ImportError:
        pass
    finally:
        sys.path[:] = saved
    for name in [m for m in sys.modules if m == "lumbar_fmu" or m.startswith("lumbar_fmu.")]:
        del sys.modules[name]
    sys.path.insert(0, here)
    import lumbar_fmu  # noqa: F811

    return lumbar_fmu, "bundled"


_pkg, _SOURCE = _import_package()
from lumbar_fmu.fmu_slave import OccupantFmuCore  # noqa: E402
from lumbar_fmu.hosts import release_pythonfmu_state  # noqa: E402
from lumbar_fmu.interface import lumbar_spine_variables  # noqa: E402

_TYPES = {"Real": Real, "Integer": Integer, "Boolean": Boolean}


class LumbarSpine(Fmi2Slave):
    author = "lumbar-fmu developers"
    description = ("Planar lumbar spine occupant model for vertical impact (T11-sacrum, seven "
                   "viscoelastic joints): seat-pan acceleration in, joint loads and injury risk out")
    license = "see the lumbar-fmu project"
    version = _pkg.__version__

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.core = OccupantFmuCore(self._log)
        for var in lumbar_spine_variables():
            self._register(var)
        try:  # pythonfmu 0.7 double free at host exit: see lumbar_fmu.hosts
            release_pythonfmu_state(kwargs.get("resources"), self.modelName)
        except Exception:  # noqa: BLE001 - never let a workaround break instantiation
            pass

    # -- variables -------------------------------------------------------------------------------
    def _register(self, var):
        cls = _TYPES[var.type]
        causality = getattr(Fmi2Causality, var.causality)
        variability = getattr(Fmi2Variability, var.variability)
        name = var.name
        getter = (lambda n=name: self.core.get(n))
        setter = None
        if var.causality in ("input", "parameter"):
            setter = (lambda value, n=name: self.core.set(n, value))
        kw = dict(causality=causality, variability=variability, description=var.description,
                  getter=getter, setter=setter)
        if var.start is not None:
            kw["start"] = var.start
        self.register_variable(cls(name, **kw), nested=False)

    def _log(self, msg, level="info"):
        status = {"info": Fmi2Status.ok, "warning": Fmi2Status.warning, "error": Fmi2Status.error,
                  "discard": Fmi2Status.discard}[level]
        try:
            self.log(msg, status)
        except Exception:  # noqa: BLE001 - logging must never raise into the host
            pass

    # -- FMI calls ------------------------------------------------------------------------------
    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        self.core.guard("setup_experiment", lambda: self.core.setup(start_time))

    def enter_initialization_mode(self):
        self.core.guard("enter_initialization_mode", self.core.enter_initialization)

    def exit_initialization_mode(self):
        self.core.guard("exit_initialization_mode", self.core.exit_initialization)

    def do_step(self, current_time, step_size):
        return bool(self.core.guard("do_step", lambda: self.core.do_step(current_time, step_size),
                                    default=False))

    def terminate(self):
        self.core.guard("terminate", self.core.terminate)

    # -- FMU state (canGetAndSetFMUstate, canSerializeFMUstate) ---------------------------------
    def _get_fmu_state(self):
        return self.core.guard("get_fmu_state", self.core.get_state, default={})

    def _set_fmu_state(self, state):
        self.core.guard("set_fmu_state", lambda: self.core.set_state(state))

    @staticmethod
    def _fmu_state_to_bytes(state):
        return OccupantFmuCore.state_to_bytes(state)

    @staticmethod
    def _fmu_state_from_bytes(data):
        return OccupantFmuCore.state_from_bytes(data)

