"""Object code of the native engines: the LLVM IR of Numba ``cfunc``s re-targeted with llvmlite.

Each entry point's module is emitted on its own: the entry renamed to its C name (hidden
visibility), every other definition made internal, so several entry points, and several FMUs in one
process, never share a symbol. Targets (``TRIPLES``): x86_64 Linux (ELF), Windows (COFF) and macOS
(Mach-O), aarch64 Linux (ELF) and macOS (Mach-O), position-independent, default code model. The
x86_64 ones for two CPU levels (``CPU_LEVELS``): any x86-64 (``engine_init``, ``engine_step``) and
x86-64-v3 (AVX2, FMA: ``engine_init_v3``, ...; about 20 % faster), which the C layer picks per
instance from CPUID; the aarch64 ones for the baseline ARMv8-A only. Numba's IR is the host's
(x86_64): its one x86 intrinsic, the reference count's atomic decrement of ``NRT_decref``, is
rewritten as the generic ``atomicrmw`` it came from before the IR is retargeted to aarch64
(``portable_ir``). What the objects still need from outside
is libm's, plus the never-taken error path of Numba (``Py*``, ``numba_*``, ``NRT_*``:
``stub_source``).
"""
from __future__ import annotations

import re
from functools import cache

import llvmlite.binding as llvm

#: platform (build/native_build.py's PLATFORMS) -> LLVM target triple; macOS 10.13 and 11.0 are the
#: oldest releases zig links for on x86_64 and Apple silicon
TRIPLES = {"linux64": "x86_64-unknown-linux-gnu", "win64": "x86_64-pc-windows-gnu",
           "darwin64": "x86_64-apple-macosx10.13.0", "aarch64-linux": "aarch64-unknown-linux-gnu",
           "aarch64-darwin": "arm64-apple-macosx11.0.0"}

#: CPU level -> (LLVM cpu name, suffix of the entry points' C names)
CPU_LEVELS = {"x86-64": ("generic", ""), "x86-64-v3": ("x86-64-v3", "_v3")}
#: the levels of an architecture's objects: the baseline (LLVM's "generic" cpu, named for x86-64 but
#: every architecture's) everywhere, the _v3 entries on x86_64 only (the C layer picks them by CPUID)
ARCH_LEVELS = {"x86_64": ("x86-64", "x86-64-v3"), "aarch64": ("x86-64",)}

#: x86's atomic decrement-and-test (LLVM's lowering of ``atomicrmw sub`` + ``icmp eq``), which
#: only x86 can select: ``%r = tail call i8 @llvm.x86.atomic.sub.cc.i64(ptr P, i64 V, i32 4)``
_X86_ATOMIC_SUB = re.compile(
    r"^([ \t]*)(%[\w.]+) = (?:tail )?call i8 @llvm\.x86\.atomic\.sub\.cc\.i64\(ptr (?:nonnull )?([^,]+), "
    r"i64 ([^,]+), i32 4\)$", re.MULTILINE)


def architecture(platform: str) -> str:
    """``x86_64`` or ``aarch64``: the processor of ``platform``."""
    return "aarch64" if TRIPLES[platform].startswith(("aarch64", "arm64")) else "x86_64"


def levels(platform: str) -> tuple[str, ...]:
    """The CPU levels (``CPU_LEVELS`` keys) the objects of ``platform`` are emitted for."""
    return ARCH_LEVELS[architecture(platform)]


def portable_ir(ir: str) -> str:
    """Numba's host IR with its x86 intrinsics replaced by generic IR of the same meaning: the
    decrement returns 1 where the old value equalled the decrement (the new value is zero)."""
    counter = iter(range(1 << 30))

    def generic(m: re.Match) -> str:
        indent, result, ptr, value = m.groups()
        k = next(counter)
        return (f"{indent}%lf.old.{k} = atomicrmw sub ptr {ptr}, i64 {value} seq_cst\n"
                f"{indent}%lf.zero.{k} = icmp eq i64 %lf.old.{k}, {value}\n"
                f"{indent}{result} = zext i1 %lf.zero.{k} to i8")

    out = _X86_ATOMIC_SUB.sub(generic, ir)
    out = re.sub(r"^declare i8 @llvm\.x86\.atomic\.sub\.cc\.i64\([^)]*\)[^\n]*$", "", out, flags=re.MULTILINE)
    if "@llvm.x86." in out:
        left = sorted(set(re.findall(r"@(llvm\.x86\.[\w.]+)", out)))
        raise RuntimeError(f"x86 intrinsics that cannot be retargeted: {', '.join(left)}")
    return out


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
    mod = llvm.parse_assembly(ir if triple.startswith("x86_64") else portable_ir(ir))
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


def object_count(entries: int, platform: str) -> int:
    """Objects of ``platform`` for ``entries`` entry points."""
    return entries * len(levels(platform))


def emit_objects(entries: dict[str, object], platform: str) -> tuple[list[bytes], set[str]]:
    """One object per entry point (``{C name: compiled cfunc}``) and CPU level for ``platform``
    (``TRIPLES``), and the external symbols they need besides libm's."""
    _initialise()
    triple = TRIPLES[platform]
    objects, external, names = [], set(), set()
    for cpu, suffix in (CPU_LEVELS[level] for level in levels(platform)):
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
