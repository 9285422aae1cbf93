"""Recipes for running the pythonfmu-backend FMUs in hosts that do not embed this Python.

A pythonfmu FMU's binary embeds CPython: in a host process that is not Python (ecos's ``proxyfmu``,
a C++ co-simulation engine, a commercial tool) libpython must be loaded first (``LD_PRELOAD`` on
Linux), and the embedded interpreter must see the site-packages holding numpy, scipy, numba (and
ideally lumbar_fmu, whose Numba cache it then reuses).
"""
from __future__ import annotations

import os
import site
import stat
import sys
import sysconfig
from pathlib import Path


def libpython() -> Path:
    """Path of the shared libpython of this interpreter (raises if Python was built static)."""
    libdir = Path(sysconfig.get_config_var("LIBDIR") or "")
    name = sysconfig.get_config_var("INSTSONAME") or sysconfig.get_config_var("LDLIBRARY") or ""
    for cand in (libdir / name, libdir / f"libpython{sys.version_info.major}.{sys.version_info.minor}.so"):
        if cand.is_file():
            return cand
    raise FileNotFoundError("this Python has no shared libpython (built without --enable-shared); "
                            "hosts that are not Python cannot load the FMU")


def python_paths() -> list[str]:
    """The site-packages folders the embedded interpreter must see."""
    paths = [p for p in site.getsitepackages() if Path(p).is_dir()]
    user = site.getusersitepackages()
    if isinstance(user, str) and Path(user).is_dir():
        paths.append(user)
    return paths


def proxyfmu_environment(base: dict | None = None, embed_python: bool = True) -> dict:
    """Environment for ecospy's ``proxyfmu`` (one process per FMU). For pythonfmu-backend FMUs
    (``embed_python``): LD_PRELOAD of libpython and PYTHONPATH of this environment's site-packages;
    native FMUs need neither. Also makes ecospy's bundled binaries executable (its wheel installs
    them without the execute bit)."""
    env = dict(os.environ if base is None else base)
    if embed_python:
        env["LD_PRELOAD"] = str(libpython())
        env["PYTHONPATH"] = os.pathsep.join(python_paths() + [p for p in env.get("PYTHONPATH", "").split(
            os.pathsep) if p])
    else:
        env.pop("LD_PRELOAD", None)
    try:
        import importlib.util

        spec = importlib.util.find_spec("ecospy")
        if spec and spec.origin:
            for exe in ("proxyfmu", "ecos"):
                f = Path(spec.origin).parent / "binaries" / exe
                if f.is_file() and not os.access(f, os.X_OK):
                    f.chmod(f.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
    except (ImportError, OSError):
        pass
    return env


def release_pythonfmu_state(resources: str | None, model_identifier: str) -> bool:
    """Work around a pythonfmu 0.7 crash at the exit of a Python host process.

    pythonfmu's binary keeps a global ``std::shared_ptr<PyState>`` and also resets it from a library
    destructor (``finalizePythonInterpreter``). At process exit the C++ static destructor frees the
    PyState first and the library destructor then releases the dangling pointer again: a double
    free that aborts the host ("corrupted double-linked list", exit status 134) after its work is
    done, in about a third of fmpy runs that free their instance (reproduced under valgrind).

    In a Python host the PyState is not needed (the host owns the interpreter, so its worker thread
    ends at once). Calling the exported ``finalizePythonInterpreter`` right after instantiation
    empties the global, and both exit-time destructors then have nothing to free. Hosts that are not
    Python processes (``sys.orig_argv`` empty: pythonfmu started the interpreter) are left alone,
    since there the PyState owns the interpreter's lifetime. Returns whether the call was made.
    """
    if not getattr(sys, "orig_argv", None) or not resources:
        return False
    import ctypes

    plat = {"linux": ("linux64", ".so"), "darwin": ("darwin64", ".dylib"), "win32": ("win64", ".dll")}
    key = "win32" if sys.platform.startswith("win") else ("darwin" if sys.platform == "darwin" else "linux")
    folder, ext = plat[key]
    lib = Path(resources).resolve().parent / "binaries" / folder / f"{model_identifier}{ext}"
    if not lib.is_file():
        return False
    try:
        mode = getattr(os, "RTLD_NOLOAD", 0) | getattr(os, "RTLD_NOW", 0)
        handle = ctypes.CDLL(str(lib), mode=mode)  # already loaded by the host: no new load
        fn = handle.finalizePythonInterpreter
    except (OSError, AttributeError):
        return False
    fn.restype = None
    fn()
    return True

