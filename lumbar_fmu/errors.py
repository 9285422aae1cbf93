"""The errors of lumbar-fmu. Every one derives from ``LumbarFmuError``, so a caller can catch one
type; each also derives from the built-in type it refines (``ValueError`` for bad input,
``RuntimeError`` for a model or run that fails), so older ``except ValueError`` code still works.
"""
from __future__ import annotations

from seats.parameters import SeatError


class LumbarFmuError(Exception):
    """Base of every error lumbar-fmu raises."""


class InputError(LumbarFmuError, ValueError):
    """An input that cannot be used: the message names it and its accepted range."""


class PulseError(InputError):
    """A pulse spec or file that cannot be used, with the reason and the accepted forms."""


class ActivationError(InputError):
    """An activation state that does not exist, or activations outside 0-1."""


class SeatParameterError(InputError, SeatError):
    """A seat that does not exist or a seat parameter outside its range (also a ``SeatError``)."""


class SpecError(InputError):
    """A sweep spec that cannot be read or names something that does not exist."""


class CaseError(InputError):
    """A study case whose inputs cannot be run, with the reason."""


class ModelError(LumbarFmuError, RuntimeError):
    """The model cannot be assembled or solved for these inputs."""


class EquilibriumError(ModelError):
    """The static solve did not converge, or the equilibrium is unstable."""


class ModelRangeError(ModelError):
    """A run whose state left the model's valid range: the message names the time, the quantity
    and the bound."""


class StudyError(LumbarFmuError, RuntimeError):
    """A study that cannot run: an output folder of another study, an unreachable scheduler."""


class CosimError(LumbarFmuError, RuntimeError):
    """A co-simulation that could not be set up or did not complete."""


class BuildError(LumbarFmuError, RuntimeError):
    """An FMU that could not be built or does not validate."""


class FmuCallError(LumbarFmuError, RuntimeError):
    """An FMI call that cannot be honoured (wrong order, bad value): logged, never raised to a host."""


def seat_error(exc: SeatError) -> SeatParameterError:
    """The ``SeatParameterError`` for a ``seats.SeatError`` (same message)."""
    return exc if isinstance(exc, SeatParameterError) else SeatParameterError(str(exc))


class MissingExtraError(LumbarFmuError, ImportError):
    """A feature whose optional dependencies are not installed."""


def require(module: str, extra: str) -> object:
    """Import ``module``, or raise MissingExtraError naming the extra that installs it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise MissingExtraError(f"this needs {module.split('.', maxsplit=1)[0]}, from the '{extra}' extra: "
                                f"pip install 'lumbar-fmu[{extra}]' ({exc})") from None
