"""Object code of the native engines: the LLVM IR of Numba ``cfunc``s re-targeted with llvmlite.

Each entry point's module is emitted on its own: the entry renamed to its C name (hidden
visibility), every other definition made internal, so several entry points, and several FMUs in one
process, never share a symbol. Targets: x86_64 Linux (ELF) and x86_64 Windows (COFF),
position-independent, default code model, each for two CPU levels (``CPU_LEVELS``): any x86-64
(``engine_init``, ``engine_step``) and x86-64-v3 (AVX2, FMA: ``engine_init_v3``, ...; about 20 %
faster), which the C layer picks per instance from CPUID. What the objects still need from outside
is libm's, plus the never-taken error path of Numba (``Py*``, ``numba_*``, ``NRT_*``:
``stub_source``).
"""
from __future__ import annotations

from functools import cache

import llvmlite.binding as llvm

#: platform folder of an FMU's binaries -> LLVM target triple (also the zig target, see link.py)
TRIPLES = {"linux64": "x86_64-unknown-linux-gnu", "win64": "x86_64-pc-windows-gnu"}

#: CPU level -> (LLVM cpu name, suffix of the entry points' C names)
CPU_LEVELS = {"x86-64": ("generic", ""), "x86-64-v3": ("x86-64-v3", "_v3")}

#: what the C runtime provides (libm on Linux, the CRT on Windows); anything else is stubbed
LIBM = {
    "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "asinh", "acosh",
    "atanh", "exp", "exp2", "expm1", "log", "log2", "log10", "log1p", "pow", "sqrt", "cbrt", "hypot",
    "fabs", "floor", "ceil", "trunc", "round", "rint", "nearbyint", "fmod", "remainder", "copysign",
    "fmin", "fmax", "erf", "erfc", "lgamma", "tgamma", "ldexp", "frexp", "modf", "nextafter",
    "memset", "memcpy", "memmove", "memcmp",
}

@cache
def _initialise() -> None:
    llvm.initialize_all_targets()
    llvm.initialize_all_asmprinters()


def _module(ir: str, native_name: str, c_name: str, triple: str, tm) -> llvm.ModuleRef:
    mod = llvm.parse_assembly(ir)
    found = False
    for f in mod.functions:
        if f.is_declaration:
            continue
        if f.name == native_name:
            f.name = c_name
            f.visibility = "hidden"
            found = True
        else:
            f.linkage = "internal"
    for g in mod.global_variables:
        if not g.is_declaration:
            g.linkage = "internal"
    if not found:
        raise RuntimeError(f"entry point {native_name} not found in its module")
    mod.triple = triple
    mod.data_layout = str(tm.target_data)
    pm = llvm.create_new_module_pass_manager()
    pm.add_global_dead_code_eliminate_pass()  # what the entry does not reach goes
    pm.add_strip_dead_prototype_pass()
    pm.run(mod, llvm.create_pass_builder(tm, llvm.create_pipeline_tuning_options()))
    mod.verify()
    return mod


def object_count(entries: int) -> int:
    """Objects per platform for ``entries`` entry points."""
    return entries * len(CPU_LEVELS)


def emit_objects(entries: dict[str, object], platform: str) -> tuple[list[bytes], set[str]]:
    """One object per entry point (``{C name: compiled cfunc}``) and CPU level for ``platform``
    (``TRIPLES``), and the external symbols they need besides libm's."""
    _initialise()
    triple = TRIPLES[platform]
    objects, external, names = [], set(), set()
    for cpu, suffix in CPU_LEVELS.values():
        tm = llvm.Target.from_triple(triple).create_target_machine(
            cpu=cpu, features="", opt=3, reloc="pic", codemodel="default")
        for c_name, fn in entries.items():
            mod = _module(fn.inspect_llvm(), fn.native_name, c_name + suffix, triple, tm)
            objects.append(tm.emit_object(mod))
            names.add(c_name + suffix)
            external |= {f.name for f in mod.functions if f.is_declaration and not f.name.startswith("llvm.")}
            external |= {g.name for g in mod.global_variables if g.is_declaration}
    return objects, external - LIBM - names


def stub_source(symbols: set[str], data: set[str]) -> str:
    """C definitions of the symbols of Numba's error path that the objects name but never reach on
    the caller-owned-memory path: functions that abort, data that is never read."""
    lines = ["/* Numba's error path, unreachable from the engines' entry points (written by",
             "   lumbar_fmu.fmi.native.objects). */", "#include <stdlib.h>", "#ifdef _WIN32", "#define HIDDEN",
             "#else", "#define HIDDEN __attribute__((visibility(\"hidden\")))", "#endif"]
    for s in sorted(symbols):
        if s in data:
            lines.append(f"HIDDEN char {s}[64];")
        else:
            lines.append(f"HIDDEN void {s}(void) {{ abort(); }}")
    return "\n".join(lines) + "\n"


def data_symbols(entries: dict[str, object]) -> set[str]:
    """The external data (not function) symbols the entry points' modules declare."""
    names = set()
    for fn in entries.values():
        mod = llvm.parse_assembly(fn.inspect_llvm())
        names |= {g.name for g in mod.global_variables if g.is_declaration}
    return names
