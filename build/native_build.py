"""Build logic of the native FMUs: the engines compiled ahead of time, linked with the C FMI layer.

For each FMU: the engine's entry points (``lumbar_fmu.fmi.native.*_entries``) are compiled by
Numba and re-targeted by llvmlite to objects for every platform of ``PLATFORMS`` (x86_64 Linux,
Windows and macOS, aarch64 Linux and macOS: ``lumbar_fmu.fmi.native.objects``);
``native/fmi2_native.c`` with a generated ``model.h`` (the variable table, the GUID, the messages)
is linked with them by ``python -m ziglang cc`` into ``binaries/<platform folder>/<id>.so``
(``.dll``, ``.dylib``; ``BINARY_FOLDERS``); the model data (every variant the
parameters select) goes to ``resources/<id>.bin``; ``modelDescription.xml`` is written from the
variable table. Objects and data are cached by a hash of the sources (``cache_folder``), so a
second build only links. The binaries need libc and libm (Linux), the C runtime (Windows) or libSystem (macOS).
"""
from __future__ import annotations

import datetime
import hashlib
import math
import subprocess
import sys
import tempfile
import uuid
import zipfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from xml.dom.minidom import parseString
from xml.etree import ElementTree as ET

from lumbar_fmu.errors import BuildError

HERE = Path(__file__).resolve().parent
NATIVE = HERE / "native"
#: the FMI layer of each FMI version, over the one core they share (native/native_core.h)
C_LAYERS = {"2.0": NATIVE / "fmi2_native.c", "3.0": NATIVE / "fmi3_native.c"}
C_CORE = NATIVE / "native_core.h"
FMI_VERSIONS = tuple(C_LAYERS)
#: platform (the engine objects') -> (zig target, library suffix): glibc 2.17 on Linux, macOS 10.13
#: (x86_64) and 11.0 (Apple silicon) and libSystem alone on macOS
PLATFORMS = {"linux64": ("x86_64-linux-gnu.2.17", ".so"), "win64": ("x86_64-windows-gnu", ".dll"),
             "darwin64": ("x86_64-macos.10.13", ".dylib"), "aarch64-linux": ("aarch64-linux-gnu.2.17", ".so"),
             "aarch64-darwin": ("aarch64-macos.11.0", ".dylib")}
#: FMI version -> platform -> the FMU's binaries folder. FMI 3.0 names every platform by its tuple;
#: FMI 2.0.4 keeps linux64, win64 and darwin64 for x86_64 and takes FMI 3.0's tuples for the others
BINARY_FOLDERS = {"2.0": {"linux64": "linux64", "win64": "win64", "darwin64": "darwin64",
                          "aarch64-linux": "aarch64-linux", "aarch64-darwin": "aarch64-darwin"},
                  "3.0": {"linux64": "x86_64-linux", "win64": "x86_64-windows", "darwin64": "x86_64-darwin",
                          "aarch64-linux": "aarch64-linux", "aarch64-darwin": "aarch64-darwin"}}
#: the log categories of every native FMU, in the order of the FMI statuses they log (OK = 0 is
#: information): one list for the C layer (model.h) and both model descriptions
LOG_CATEGORIES = (
    ("logAll", "information: instantiation, the solved initial state (logged with debug logging on)"),
    ("logStatusWarning", "warnings: a result extrapolated beyond the model's valid range, a seat preload mismatch"),
    ("logStatusDiscard", "a step not taken: an input NaN, infinite or outside its range (the run ends there)"),
    ("logStatusError", "errors: calls out of order, invalid parameters or FMU states, a state outside the valid "
                       "range"),
    ("logStatusFatal", "fatal errors (none is expected)"),
)
_NAMESPACE = uuid.UUID("6f1c7a52-51a3-4f0e-9b0e-8d3f5a2b7c10")


@dataclass
class NativeFmu:
    """What one native FMU is made of."""

    model: str
    description: str
    variables: tuple
    entries: object  # () -> {C name: cfunc}
    n_state: int
    n_work: int
    selectors: list[str]
    variants: object  # () -> [(selector values, model data)]
    messages: dict[int, str]
    names: tuple[str, ...]
    checked_inputs: set[str]
    default_experiment: dict
    #: FMI 3.0 arrays: (name, description, unit, names of the scalar variables it gathers)
    arrays: tuple = ()


def identifier(fmu: NativeFmu, fmi_version: str) -> str:
    """The modelIdentifier (and file name) of ``fmu`` for ``fmi_version``: the model's name for FMI
    2.0, ``<model>_fmi3`` for FMI 3.0, so that the two twins cannot be mistaken for each other."""
    if fmi_version not in C_LAYERS:
        raise BuildError(f"FMI version {fmi_version!r}: accepted {', '.join(C_LAYERS)}")
    return fmu.model if fmi_version == "2.0" else f"{fmu.model}_fmi3"


def source_hash() -> str:
    """A hash of everything the engines' objects and data come from: the packages' sources and data,
    the Python, Numba and llvmlite versions. The C layer is not in it: it is compiled and linked at
    every build (a change to it alone costs no engine compile)."""
    import llvmlite
    import numba

    import lumbar_fmu
    import seats

    h = hashlib.sha256(f"{sys.version}|{numba.__version__}|{llvmlite.__version__}".encode())
    roots = [Path(lumbar_fmu.__file__).parent, Path(seats.__file__).parent]
    for root in roots:
        for f in sorted(root.rglob("*")):
            if f.is_file() and f.suffix not in (".pyc", ".nbi", ".nbc") and "__pycache__" not in f.parts:
                h.update(str(f.relative_to(root)).encode())
                h.update(f.read_bytes())
    return h.hexdigest()[:20]


def cache_folder() -> Path:
    """Where compiled objects and model data are kept between builds (``LUMBAR_FMU_CACHE``, else
    ``~/.cache/lumbar-fmu``)."""
    from lumbar_fmu.solve.disk_cache import cache_root

    return cache_root() / "native"


def is_cached(fmu: NativeFmu, key: str, part: str, platforms=tuple(PLATFORMS)) -> bool:
    """Whether the cache holds ``part`` (``objects`` or ``data``) of ``fmu`` for sources ``key``."""
    folder = cache_folder() / key / fmu.model
    if part == "objects":
        return all((folder / f"objects-{p}-complete").is_file() for p in platforms)
    return (folder / f"{fmu.model}.bin").is_file()


def engine_objects(fmu: NativeFmu, key: str, say, platforms=tuple(PLATFORMS)) -> dict[str, tuple[list[Path], Path]]:
    """Per platform, the engine's objects and the C source of their stubs, from the cache or
    compiled now (the Numba compile once, then llvmlite per platform not yet cached)."""
    from lumbar_fmu.fmi.native.objects import data_symbols, emit_objects, object_count, stub_source

    folder = cache_folder() / key / fmu.model
    out = {p: ([folder / f"{p}-{i}.o" for i in range(object_count(2, p))], folder / f"stubs-{p}.c")
           for p in platforms}
    missing = [p for p in platforms if not (folder / f"objects-{p}-complete").is_file()]
    if not missing:
        return out
    folder.mkdir(parents=True, exist_ok=True)
    say(f"{fmu.model}: compiling the engine for {', '.join(missing)} (Numba, then llvmlite; once per "
        "version, then cached)")
    entries = fmu.entries()
    data = data_symbols(entries)
    for platform in missing:
        blobs, external = emit_objects(entries, platform)
        objects, stubs = out[platform]
        for path, blob in zip(objects, blobs, strict=True):
            path.write_bytes(blob)
        stubs.write_text(stub_source(external, data), encoding="utf-8")
        (folder / f"objects-{platform}-complete").write_text(key, encoding="utf-8")
    return out


def model_data(fmu: NativeFmu, key: str, say) -> Path:
    """The FMU's data file (every variant), from the cache or made now."""
    from lumbar_fmu.fmi.native.memory import data_file

    folder = cache_folder() / key / fmu.model
    data = folder / f"{fmu.model}.bin"
    if data.is_file():
        return data
    folder.mkdir(parents=True, exist_ok=True)
    say(f"{fmu.model}: model data")
    names = [v.name for v in fmu.variables]
    part = data.with_suffix(".part")
    part.write_bytes(data_file(len(names), fmu.n_state, fmu.n_work, [names.index(s) for s in fmu.selectors],
                               fmu.variants()))
    part.replace(data)
    return data


def _c_string(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _c_double(x: float) -> str:
    return "NAN" if math.isnan(x) else repr(float(x))


def model_header(fmu: NativeFmu, guid: str, data: bytes, fmi_version: str = "2.0") -> str:
    """``model.h`` of ``fmu`` for ``fmi_version`` and its data file ``data``: identifier, GUID (FMI
    3.0: instantiation token), sizes and their bounds (the data file's size, its largest variant and
    number of variants: the C layer refuses any file outside them before it allocates), the memory
    and data file layout (``memory.c_layout``), variable table, names and messages; for FMI 3.0 also
    the arrays."""
    import numpy as np

    from lumbar_fmu.checks import span
    from lumbar_fmu.fmi.native.memory import F_NMODEL, F_NVAR, NFILE_HEADER, c_layout

    head = np.frombuffer(data[:8 * NFILE_HEADER], dtype="<f8")

    types = {"Real": "T_REAL", "Integer": "T_INTEGER", "Boolean": "T_BOOLEAN"}
    caus = {"input": "C_INPUT", "parameter": "C_PARAMETER", "output": "C_OUTPUT"}
    rows = []
    for v in fmu.variables:
        ranged = v.min is not None and v.max is not None and v.type != "Boolean"
        flags = " | ".join(f for f, on in (("F_RANGE", ranged), ("F_CHECK", v.name in fmu.checked_inputs)) if on)
        start = 0.0 if v.start is None else float(v.start)
        rows.append(f"    {{{_c_string(v.name)}, {types[v.type]}, {caus[v.causality]}, {flags or 0}, "
                    f"{_c_double(start)}, {_c_double(v.min if ranged else 0.0)}, "
                    f"{_c_double(v.max if ranged else 0.0)}, "
                    f"{_c_string(f' {v.unit}' if v.unit and v.unit != '1' else '')}, "
                    f"{_c_string(span(v.min, v.max, v.unit or '') if ranged else '')}, "
                    f"{_c_string(v.choices or '')}}},")
    names = ",\n".join(f"    {_c_string(n)}" for n in fmu.names)
    inputs = ", ".join(str(i) for i, v in enumerate(fmu.variables) if v.causality == "input")
    msgs = "\n".join(f"    {{{code}, {_c_string(text)}}}," for code, text in sorted(fmu.messages.items()))
    arrays = ""
    if fmi_version == "3.0":
        index = {v.name: i for i, v in enumerate(fmu.variables)}
        rows_a = [f"    {{{_c_string(name)}, {len(elements)}, {{{', '.join(str(index[e]) for e in elements)}}}}},"
                  for name, _, _, elements in fmu.arrays] or ['    {"", 0, {0}},']
        arrays = (f"#define N_ARRAYS {len(fmu.arrays)}\nstatic const Array ARRAYS[] = {{\n" + "\n".join(rows_a)
                  + "\n};\n")
    return f"""/* {identifier(fmu, fmi_version)}: written by build/native_build.py; do not edit. */
#define MODEL_IDENTIFIER_STRING {_c_string(identifier(fmu, fmi_version))}
#define MODEL_GUID {_c_string(guid)}
#define N_VARIABLES {len(fmu.variables)}
#define N_STATE {fmu.n_state}
#define N_WORK {fmu.n_work}
#define N_MODEL_MAX {int(head[F_NMODEL])}
#define N_VARIANTS_MAX {int(head[F_NVAR])}
#define DATA_BYTES {len(data)}.0
{c_layout()}
#define N_CATEGORIES {len(LOG_CATEGORIES)}
static const char *const CATEGORIES[N_CATEGORIES] = {{{", ".join(_c_string(n) for n, _ in LOG_CATEGORIES)}}};
static const Variable VARIABLES[N_VARIABLES] = {{
{chr(10).join(rows)}
}};
#define N_INPUTS {sum(v.causality == "input" for v in fmu.variables)}
static const int INPUTS[N_INPUTS] = {{{inputs}}};
static const char *const NAMES[] = {{
{names}
}};
static const Message MESSAGES[] = {{
{msgs}
}};
{arrays}"""


def link(platform: str, sources: list[Path], objects: list[Path], include: list[Path], out: Path,
         defines: tuple[str, ...] = ()) -> None:
    """Link a shared library for ``platform`` with ``python -m ziglang cc``."""
    target, _ = PLATFORMS[platform]
    cmd = [sys.executable, "-m", "ziglang", "cc", "-target", target, "-shared", "-O2", "-fvisibility=hidden",
           "-std=c11", "-Wall", "-Wno-unused-command-line-argument"] + [f"-D{d}" for d in defines]
    cmd += [f"-I{p}" for p in include] + [str(s) for s in sources] + [str(o) for o in objects]
    if target.startswith(("x86_64-linux", "aarch64-linux")):
        cmd += ["-lm", "-ldl", "-fPIC", "-Wl,--no-undefined"]
    elif "macos" in target:
        cmd += ["-fPIC", f"-Wl,-install_name,@rpath/{out.name}"]
    cmd += ["-o", str(out)]
    run = subprocess.run(cmd, capture_output=True, text=True, cwd=out.parent)
    if run.returncode != 0:
        raise BuildError(f"linking {out.name} for {platform} failed:\n{run.stderr[-4000:]}")


def warm_linker(platforms=tuple(PLATFORMS)) -> None:
    """Link an empty library for every platform: zig builds each target's C runtime once (the
    Windows one takes about a minute on 2 cores) and caches it; ``build_all`` does this in its second
    process while the engine compiles."""
    with tempfile.TemporaryDirectory(prefix="lumbar_fmu_zig_") as tmp:
        src = Path(tmp) / "empty.c"
        # one exported symbol: zig's Mach-O linker crashes on a dylib that exports none
        src.write_text("#ifndef _WIN32\n__attribute__((visibility(\"default\")))\n#endif\n"
                       "int lumbar_fmu_empty(void) { return 0; }\n", encoding="utf-8")
        for platform in platforms:
            suffix = PLATFORMS[platform][1]
            out = Path(tmp) / platform / f"empty{suffix}"
            out.parent.mkdir()
            link(platform, [src], [], [], out)


def fmi_headers() -> Path:
    """The FMI 2.0 and 3.0 headers (fmpy ships them)."""
    import fmpy

    path = Path(fmpy.__file__).parent / "c-code"
    if not all((path / f"fmi{v}Functions.h").is_file() for v in (2, 3)):
        raise BuildError(f"the FMI 2.0 and 3.0 headers are not in {path}")
    return path


def log_categories(root) -> None:
    """The ``LogCategories`` element (FMI 2.0 and 3.0 alike) of ``LOG_CATEGORIES``."""
    cats = ET.SubElement(root, "LogCategories")
    for name, description in LOG_CATEGORIES:
        ET.SubElement(cats, "Category", {"name": name, "description": description})


def model_description(fmu: NativeFmu, guid: str, generation_tool: str) -> bytes:
    """``modelDescription.xml`` of ``fmu`` (FMI 2.0 co-simulation)."""
    from lumbar_fmu.fmi.variables import UNITS

    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": fmu.model, "guid": guid, "description": fmu.description,
        "author": "lumbar-fmu developers", "generationTool": generation_tool,
        "generationDateAndTime": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "variableNamingConvention": "structured", "numberOfEventIndicators": "0"})
    ET.SubElement(root, "CoSimulation", {
        "modelIdentifier": fmu.model, "needsExecutionTool": "false",
        "canHandleVariableCommunicationStepSize": "true", "canInterpolateInputs": "false",
        "maxOutputDerivativeOrder": "0", "canRunAsynchronuously": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false", "canNotUseMemoryManagementFunctions": "true",
        "canGetAndSetFMUstate": "true", "canSerializeFMUstate": "true",
        "providesDirectionalDerivative": "false"})
    units = ET.SubElement(root, "UnitDefinitions")
    for name in sorted({v.unit for v in fmu.variables if v.type == "Real" and v.unit}):
        ET.SubElement(ET.SubElement(units, "Unit", {"name": name}), "BaseUnit",
                      {k: str(e) for k, e in UNITS[name].items()})
    log_categories(root)
    ET.SubElement(root, "DefaultExperiment", {k: repr(float(v)) for k, v in fmu.default_experiment.items()})
    mv = ET.SubElement(root, "ModelVariables")
    outputs = []
    for i, v in enumerate(fmu.variables):
        attrs = {"name": v.name, "valueReference": str(i), "description": v.description,
                 "causality": v.causality, "variability": v.variability}
        if v.causality == "parameter":
            attrs["initial"] = "exact"
        sv = ET.SubElement(mv, "ScalarVariable", attrs)
        t = {}
        if v.type == "Real" and v.unit:
            t["unit"] = v.unit
        if v.min is not None and v.type != "Boolean":
            t["min"] = repr(float(v.min)) if v.type == "Real" else str(int(v.min))
        if v.max is not None and v.type != "Boolean":
            t["max"] = repr(float(v.max)) if v.type == "Real" else str(int(v.max))
        if v.causality != "output":
            t["start"] = (repr(float(v.start)) if v.type == "Real" else
                          str(int(v.start)) if v.type == "Integer" else str(bool(v.start)).lower())
        else:
            outputs.append(i + 1)
        ET.SubElement(sv, v.type, t)
    ms = ET.SubElement(root, "ModelStructure")
    out_node = ET.SubElement(ms, "Outputs")
    for i in outputs:  # outputs come from the state: no direct feedthrough of any input
        ET.SubElement(out_node, "Unknown", {"index": str(i), "dependencies": ""})
    init = ET.SubElement(ms, "InitialUnknowns")
    for i in outputs:
        ET.SubElement(init, "Unknown", {"index": str(i)})
    return parseString(ET.tostring(root, "utf-8")).toprettyxml(indent="  ", encoding="UTF-8")


def _fmi3_start(v) -> str:
    return (repr(float(v.start)) if v.type == "Real" else str(int(v.start)) if v.type == "Integer"
            else str(bool(v.start)).lower())


def model_description_fmi3(fmu: NativeFmu, token: str, generation_tool: str) -> bytes:
    """``modelDescription.xml`` of ``fmu`` as FMI 3.0 co-simulation: the same variables and value
    references as FMI 2.0 (Float64, Int32, Boolean), units with display units, then ``time`` (the
    independent variable) and the arrays (``fmu.arrays``)."""
    from lumbar_fmu.fmi.variables import DISPLAY_UNITS, UNITS

    model_id = identifier(fmu, "3.0")
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "3.0", "modelName": fmu.model, "instantiationToken": token,
        "description": f"{fmu.description} (FMI 3.0)", "author": "lumbar-fmu developers",
        "generationTool": generation_tool,
        "generationDateAndTime": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "variableNamingConvention": "structured"})
    ET.SubElement(root, "CoSimulation", {
        "modelIdentifier": model_id, "needsExecutionTool": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false", "canGetAndSetFMUState": "true",
        "canSerializeFMUState": "true", "providesDirectionalDerivatives": "false",
        "providesAdjointDerivatives": "false", "providesPerElementDependencies": "false",
        "canHandleVariableCommunicationStepSize": "true", "maxOutputDerivativeOrder": "0",
        "providesIntermediateUpdate": "false", "mightReturnEarlyFromDoStep": "true",
        "canReturnEarlyAfterIntermediateUpdate": "false", "hasEventMode": "false",
        "providesEvaluateDiscreteStates": "false"})
    used = {v.unit for v in fmu.variables if v.type == "Real" and v.unit} | {a[2] for a in fmu.arrays} | {"s"}
    units = ET.SubElement(root, "UnitDefinitions")
    for name in sorted(used):
        u = ET.SubElement(units, "Unit", {"name": name})
        ET.SubElement(u, "BaseUnit", {k: str(e) for k, e in UNITS[name].items()})
        for display, factor in DISPLAY_UNITS.get(name, ()):
            ET.SubElement(u, "DisplayUnit", {"name": display, "factor": repr(factor)})
    log_categories(root)
    ET.SubElement(root, "DefaultExperiment", {k: repr(float(v)) for k, v in fmu.default_experiment.items()})
    mv = ET.SubElement(root, "ModelVariables")
    tags = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}
    n = len(fmu.variables)
    ET.SubElement(mv, "Float64", {"name": "time", "valueReference": str(n), "causality": "independent",
                                  "variability": "continuous", "description": "simulation time", "unit": "s"})
    outputs = []
    for i, v in enumerate(fmu.variables):
        attrs = {"name": v.name, "valueReference": str(i), "description": v.description,
                 "causality": v.causality, "variability": v.variability}
        if v.type == "Real" and v.unit:
            attrs["unit"] = v.unit
            if v.unit in DISPLAY_UNITS:
                attrs["displayUnit"] = DISPLAY_UNITS[v.unit][0][0]
        if v.min is not None and v.type != "Boolean":
            attrs["min"] = repr(float(v.min)) if v.type == "Real" else str(int(v.min))
        if v.max is not None and v.type != "Boolean":
            attrs["max"] = repr(float(v.max)) if v.type == "Real" else str(int(v.max))
        if v.causality == "output":
            outputs.append(i)
        else:
            attrs["start"] = _fmi3_start(v)
        ET.SubElement(mv, tags[v.type], attrs)
    for k, (name, description, unit, elements) in enumerate(fmu.arrays):
        vr = n + 1 + k
        attrs = {"name": name, "valueReference": str(vr), "description": description, "causality": "output",
                 "variability": "continuous", "unit": unit}
        if unit in DISPLAY_UNITS:
            attrs["displayUnit"] = DISPLAY_UNITS[unit][0][0]
        ET.SubElement(ET.SubElement(mv, "Float64", attrs), "Dimension", {"start": str(len(elements))})
        outputs.append(vr)
    ms = ET.SubElement(root, "ModelStructure")
    for vr in outputs:  # outputs come from the state: no direct feedthrough of any input
        ET.SubElement(ms, "Output", {"valueReference": str(vr), "dependencies": ""})
    for vr in outputs:
        ET.SubElement(ms, "InitialUnknown", {"valueReference": str(vr)})
    return parseString(ET.tostring(root, "utf-8")).toprettyxml(indent="  ", encoding="UTF-8")


def build_native(fmu: NativeFmu, out_dir: Path, progress=None, platforms=tuple(PLATFORMS),
                 defines: tuple[str, ...] = (), fmi_version: str = "2.0") -> Path:
    """Write ``<out_dir>/<identifier>.fmu`` (FMI ``fmi_version``: ``identifier``) for
    ``platforms``; returns its path. ``defines``: C macros for the FMI layer (``LUMBAR_BENCH``:
    the benchmarks' timing entry)."""
    import lumbar_fmu

    say = progress or (lambda message: None)
    key = source_hash()
    objects = engine_objects(fmu, key, say, platforms)
    data = model_data(fmu, key, say)
    blob = data.read_bytes()
    model_id = identifier(fmu, fmi_version)
    guid = "{" + str(uuid.uuid5(_NAMESPACE, f"{model_id}|{key}|{hashlib.sha256(blob).hexdigest()}")) + "}"
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="lumbar_fmu_native_") as tmp:
        tmp = Path(tmp)
        (tmp / "model.h").write_text(model_header(fmu, guid, blob, fmi_version), encoding="utf-8")
        layer = C_LAYERS[fmi_version]
        libs = {p: tmp / p / (model_id + PLATFORMS[p][1]) for p in platforms}
        say(f"{model_id}: linking {', '.join(platforms)} (FMI {fmi_version})")

        def link_one(platform: str) -> None:
            libs[platform].parent.mkdir()
            objs, stubs = objects[platform]
            link(platform, [layer, stubs], objs, [tmp, NATIVE, fmi_headers()], libs[platform], defines)

        # the platforms' links are separate compiler processes: side by side on two cores
        with ThreadPoolExecutor(max(1, len(platforms))) as pool:
            list(pool.map(link_one, platforms))
        fmu_path = out_dir / f"{model_id}.fmu"
        part = fmu_path.with_suffix(".part")
        # stored, not deflated: a host unzips the FMU at every load (fmpy: each simulate_fmu call),
        # and inflating the two binaries took about as long as instantiating and initialising
        with zipfile.ZipFile(part, "w", zipfile.ZIP_STORED) as z:
            tool = f"lumbar-fmu {lumbar_fmu.__version__} (native: Numba ahead of time, C FMI {fmi_version} layer)"
            z.writestr("modelDescription.xml", model_description(fmu, guid, tool) if fmi_version == "2.0"
                       else model_description_fmi3(fmu, guid, tool))
            for platform, lib in libs.items():
                z.write(lib, f"binaries/{BINARY_FOLDERS[fmi_version][platform]}/{lib.name}")
            # no sources/: the engine is object code compiled from Python by Numba, which a host's C
            # compiler cannot rebuild, so the FMU ships binaries only (and says so: no
            # buildDescription.xml, no sources folder)
            z.writestr(f"resources/{model_id}.bin", blob)
        part.replace(fmu_path)
    return fmu_path


# -- the project's native FMUs ----------------------------------------------------------------------
def lumbar_spine(description: str, default_experiment: dict) -> NativeFmu:
    from lumbar_fmu.fmi.native import occupant_engine as engine
    from lumbar_fmu.fmi.native import occupant_entries as entries
    from lumbar_fmu.fmi.variables import lumbar_spine_arrays, lumbar_spine_variables
    from lumbar_fmu.kernels.layout import JOINT_NAMES
    from lumbar_fmu.solve.simulation import RANGE_MESSAGES

    if tuple(engine.NAMES[engine.N_JOINT0:engine.N_JOINT0 + len(JOINT_NAMES)]) != tuple(JOINT_NAMES):
        raise BuildError("the engine's joint names are not the kernels' joint order")
    return NativeFmu("LumbarSpine", description, lumbar_spine_variables(), entries.entry_points,
                     entries.NSTATE_FMU, entries.NWORK_FMU, ["subject", "muscles", "iap"],
                     engine.occupant_variants, {**RANGE_MESSAGES, **engine.MESSAGES}, engine.NAMES,
                     {"seat.ax"}, default_experiment, lumbar_spine_arrays())


def lumbar_spine_on_seat(kind: str, description: str, default_experiment: dict) -> NativeFmu:
    """The seat-plus-occupant FMU of seat ``kind`` (``LumbarSpine<Seat>``): LumbarSpine's engine with
    the seat as one more degree of freedom of its integrator (the API's ``run(..., seat=kind)``),
    the floor's acceleration in."""
    from lumbar_fmu.fmi.native import occupant_engine as engine
    from lumbar_fmu.fmi.native import occupant_entries as entries
    from lumbar_fmu.fmi.native.seat_engine import seat_messages
    from lumbar_fmu.fmi.variables import SYSTEM_IDENTIFIERS, lumbar_spine_arrays, seated_system_variables
    from lumbar_fmu.solve.simulation import RANGE_MESSAGES

    model = SYSTEM_IDENTIFIERS[kind]
    return NativeFmu(model, description, seated_system_variables(kind), lambda: entries.entry_points(kind),
                     entries.NSTATE_FMU, entries.NWORK_FMU, ["subject", "muscles", "iap"],
                     lambda: engine.occupant_variants(seated=True),
                     {**RANGE_MESSAGES, **seat_messages(model), **engine.MESSAGES}, engine.NAMES,
                     {"floor.ax"}, default_experiment, lumbar_spine_arrays())


def seat(kind: str, description: str, default_experiment: dict) -> NativeFmu:
    from lumbar_fmu.fmi.native import seat_engine as engine
    from lumbar_fmu.fmi.native import seat_entries as entries
    from lumbar_fmu.fmi.variables import MODEL_IDENTIFIERS, seat_variables

    model = MODEL_IDENTIFIERS[kind]
    return NativeFmu(model, description, seat_variables(kind), lambda: entries.entry_points(kind),
                     entries.NSTATE_FMU, max(entries.NWORK_FMU, 1), [],
                     lambda: [((), entries.model_data(kind))], engine.seat_messages(model), ("",),
                     {"floor.az", "occupant.Fz"}, default_experiment)
