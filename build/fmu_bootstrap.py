"""Import the project's packages inside an FMU (copied into each FMU's resources as
``lumbar_fmu_bootstrap.py``; the entry scripts call ``import_packages(__file__)``).

An installed ``lumbar_fmu`` (with ``seats``) of the same version as the copy bundled in the FMU is
preferred, so its Numba cache is reused and a new process does not recompile; otherwise the bundled
copy is imported. Several FMUs of the project in one process share whichever was imported first.
"""
import os
import sys

PACKAGES = ("lumbar_fmu", "seats")


def pin_globals(namespace):
    """Work around a pythonfmu 0.7 reference-count bug; call ``pin_globals(globals())`` at the top of
    every entry script.

    pythonfmu's ``findClass`` (PySlaveInstance.cpp) imports the entry module, runs its source again
    in the module's globals, then ends with ``Py_DECREF(pGlobals)`` on the borrowed reference that
    ``PyModule_GetDict`` returned: each fmi2Instantiate drops one reference too many from the entry
    module's ``__dict__``. A thin entry script holds few references to it, so the dict is freed
    while the module still uses it, and the next instantiation in the process fails ("module has
    no attribute ''") or crashes: seen in libcosim, which instantiates the FMUs anew for every
    execution. The entry source runs once per findClass (twice on the first), so one reference
    taken here per run gives back what findClass takes. Elsewhere (the build) it only keeps a module
    dict alive.
    """
    import ctypes

    ctypes.pythonapi.Py_IncRef(ctypes.py_object(namespace))


def import_packages(entry_file):
    """Import lumbar_fmu and seats; returns (lumbar_fmu module, "installed" | "bundled" | "loaded")."""
    if "lumbar_fmu" in sys.modules and "seats" in sys.modules:
        return sys.modules["lumbar_fmu"], "loaded"
    here = os.path.dirname(os.path.abspath(entry_file))
    try:
        with open(os.path.join(here, "lumbar_fmu", "VERSION"), encoding="utf-8") as f:
            bundled = f.read().strip()
    except OSError:
        bundled = None
    saved = list(sys.path)
    try:
        sys.path[:] = [p for p in sys.path if os.path.abspath(p or ".") != here]
        import lumbar_fmu
        import seats

        if bundled is None or getattr(lumbar_fmu, "__version__", None) == bundled:
            return lumbar_fmu, "installed"
    except ImportError:
        pass
    finally:
        sys.path[:] = saved
    for name in [m for m in sys.modules if m.split(".")[0] in PACKAGES]:
        del sys.modules[name]
    sys.path.insert(0, here)
    import lumbar_fmu
    import seats  # noqa: F401

    return lumbar_fmu, "bundled"
