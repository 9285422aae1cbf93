"""Build logic of the FMUs: stage the package, run pythonfmu, post-process modelDescription.xml.

pythonfmu 0.7 writes no units, no InitialUnknowns, no min/max and no DefaultExperiment, so its FMUs
fail ``fmpy validate``. ``finish_model_description`` adds them from the package's variable tables
(``lumbar_fmu.fmi.variables``), and every build is checked with ``fmpy.validation.validate_fmu``:
a build that does not validate with zero messages fails. Every FMU's entry script comes from the
one template ``ENTRY``.
"""
from __future__ import annotations

import shutil
import tempfile
import zipfile
from pathlib import Path
from xml.dom.minidom import parseString
from xml.etree import ElementTree as ET

from lumbar_fmu.errors import BuildError

HERE = Path(__file__).resolve().parent

#: Python packages the FMU needs at run time (for ``pythonfmu deploy``): resources/requirements.txt.
RUNTIME_REQUIREMENTS = ("numpy>=1.26", "scipy>=1.11", "numba>=0.59")


def _stage_packages(dest: Path) -> list[Path]:
    """Copy lumbar_fmu and seats (and the import bootstrap) into ``dest`` for the FMU's resources."""
    import lumbar_fmu
    import seats

    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.nbi", "*.nbc", "_build")
    staged = []
    for mod in (lumbar_fmu, seats):
        src = Path(mod.__file__).resolve().parent
        pkg = dest / src.name
        shutil.copytree(src, pkg, ignore=ignore)
        staged.append(pkg)
    (dest / "lumbar_fmu" / "VERSION").write_text(lumbar_fmu.__version__ + "\n", encoding="utf-8")
    boot = dest / "lumbar_fmu_bootstrap.py"
    shutil.copy2(HERE / "fmu_bootstrap.py", boot)
    staged.append(boot)
    return staged


def finish_model_description(fmu: Path, variables, generation_tool: str,
                             default_experiment: dict) -> None:
    """Rewrite ``modelDescription.xml`` of ``fmu`` so that it validates cleanly.

    ``variables`` is the FMU's variable table (``lumbar_fmu.fmi.variables.Variable`` rows). Adds
    UnitDefinitions, a unit on every Real, descriptions, min/max, ModelStructure/InitialUnknowns, a
    DefaultExperiment and the generation tool.
    """
    entries, root = _read_model_description(fmu)
    root.set("generationTool", generation_tool)
    table = {v.name: v for v in variables}

    _unit_definitions(root, {v.unit for v in variables if v.type == "Real"})

    mv = root.find("ModelVariables")
    outputs = []
    for i, sv in enumerate(mv.findall("ScalarVariable"), start=1):
        var = table.get(sv.get("name"))
        if var is None:
            raise BuildError(f"variable {sv.get('name')} is not in the variable table")
        sv.set("description", var.description)
        typ = sv.find(var.type)
        if var.type == "Real":
            typ.set("unit", var.unit)
        if var.min is not None and var.type in ("Real", "Integer"):
            typ.set("min", repr(var.min) if var.type == "Real" else str(int(var.min)))
        if var.max is not None and var.type in ("Real", "Integer"):
            typ.set("max", repr(var.max) if var.type == "Real" else str(int(var.max)))
        if var.causality == "output":
            outputs.append(i)
            sv.attrib.pop("initial", None)
            typ.attrib.pop("start", None)

    for old in root.findall("ModelStructure"):
        root.remove(old)
    ms = ET.SubElement(root, "ModelStructure")
    out_node = ET.SubElement(ms, "Outputs")
    for i in outputs:
        ET.SubElement(out_node, "Unknown", {"index": str(i)})
    init = ET.SubElement(ms, "InitialUnknowns")
    for i in outputs:
        ET.SubElement(init, "Unknown", {"index": str(i)})

    for old in root.findall("DefaultExperiment"):
        root.remove(old)
    de = ET.Element("DefaultExperiment", {k: repr(float(v)) for k, v in default_experiment.items()})
    children = list(root)
    root.insert(children.index(mv), de)

    _write_model_description(fmu, entries, root)


def _read_model_description(fmu: Path):
    with zipfile.ZipFile(fmu) as z:
        entries = {n: z.read(n) for n in z.namelist()}
    return entries, ET.fromstring(entries["modelDescription.xml"])


def _write_model_description(fmu: Path, entries: dict, root) -> None:
    xml = parseString(ET.tostring(root, "utf-8")).toprettyxml(indent="  ", encoding="UTF-8")
    entries["modelDescription.xml"] = xml
    tmp = fmu.with_suffix(".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in entries.items():
            z.writestr(name, data)
    tmp.replace(fmu)


def _unit_definitions(root, used) -> None:
    """(Re)write UnitDefinitions for the unit names ``used``, right after CoSimulation (FMI 2.0
    element order)."""
    from lumbar_fmu.fmi.variables import UNITS

    for old in root.findall("UnitDefinitions"):
        root.remove(old)
    units = ET.Element("UnitDefinitions")
    for name in sorted(used):
        u = ET.SubElement(units, "Unit", {"name": name})
        ET.SubElement(u, "BaseUnit", {k: str(e) for k, e in UNITS[name].items()})
    children = list(root)
    root.insert(children.index(root.find("CoSimulation")) + 1, units)


def validate(fmu: Path) -> list[str]:
    """Messages of ``fmpy.validation.validate_fmu`` (empty when the FMU is clean)."""
    from fmpy.validation import validate_fmu

    return list(validate_fmu(str(fmu)))


#: the entry script of every FMU (unique module and class names: two FMUs whose entry scripts
#: share a module name cannot load in one process). Thin on purpose: the model, its Numba kernels,
#: its FMI behaviour and its variable table live in the packages it imports (Numba kernels defined
#: here would segfault the host at fmi2Instantiate).
ENTRY = '''"""FMU entry script of {model}.fmu: {description} (pythonfmu 0.7, FMI 2.0 co-simulation).
Written by build/fmu_build.py; the FMU carries a copy of the packages in its resources."""
from lumbar_fmu_bootstrap import import_packages, pin_globals

pin_globals(globals())  # pythonfmu 0.7 over-releases this dict: see lumbar_fmu_bootstrap
_pkg, _SOURCE = import_packages(__file__)

from lumbar_fmu.fmi.pythonfmu_adapter import GuardedSlave  # noqa: E402
from {core_module} import {core_expr}  # noqa: E402


class {model}(GuardedSlave):
    description = {description!r}
    core_class = {core_value}
'''


def build_fmu(model: str, description: str, core: tuple[str, str, str], out_dir: Path, variables,
              default_experiment: dict, extra_files: dict[str, str] | None = None) -> Path:
    """Build FMU ``model`` with the package bundled, then finish and validate it. ``core``: the
    module, import and expression of its ``FmuMachine`` class."""
    from pythonfmu import __version__ as pythonfmu_version
    from pythonfmu.builder import FmuBuilder

    import lumbar_fmu

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="lumbar_fmu_build_") as tmp:
        tmp = Path(tmp)
        script = tmp / f"{model.lower()}_fmu.py"
        module, imported, value = core
        script.write_text(ENTRY.format(model=model, description=description, core_module=module,
                                       core_expr=imported, core_value=value), encoding="utf-8")
        req = tmp / "requirements.txt"
        req.write_text("\n".join(RUNTIME_REQUIREMENTS) + "\n", encoding="utf-8")
        files = _stage_packages(tmp) + [req]
        for name, text in (extra_files or {}).items():
            f = tmp / name
            f.write_text(text, encoding="utf-8")
            files.append(f)
        fmu = FmuBuilder.build_FMU(script, dest=out_dir, project_files=files,
                                   canGetAndSetFMUstate=True, canSerializeFMUstate=True)
    fmu = Path(fmu)
    finish_model_description(fmu, variables,
                             f"lumbar-fmu {lumbar_fmu.__version__} (PythonFMU {pythonfmu_version})",
                             default_experiment)
    problems = validate(fmu)
    if problems:
        raise BuildError(f"{fmu.name} does not validate:\n" + "\n".join(problems))
    return fmu


#: the FMU backends: native (the default: C FMI layer and the kernels compiled ahead of time, no
#: Python at run time) and pythonfmu (the FMU embeds the host's Python and steps the Python code)
BACKENDS = ("native", "pythonfmu")
LUMBAR_SPINE_DESCRIPTION = ("Planar lumbar spine occupant model for vertical impact (T11-sacrum, seven "
                            "viscoelastic joints): seat-pan acceleration in, joint loads and injury risk out")
LUMBAR_SPINE_EXPERIMENT = {"startTime": 0.0, "stopTime": 0.3, "stepSize": 0.001}


def _native():
    """``native_build.py`` beside this file, loaded under a unique name."""
    import importlib.util
    import sys

    name = "lumbar_fmu_native_build_logic"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, HERE / "native_build.py")
        mod = importlib.util.module_from_spec(spec)
        sys.modules[name] = mod
        spec.loader.exec_module(mod)
    return sys.modules[name]


def check_backend(backend: str) -> str:
    if backend not in BACKENDS:
        raise BuildError(f"unknown FMU backend {backend!r}: accepted {', '.join(BACKENDS)}")
    return backend


def check_platforms(platforms: "tuple[str, ...] | list[str] | None") -> tuple[str, ...]:
    """The native platforms asked for (``native_build.PLATFORMS``; None: all), refused when unknown."""
    known = tuple(_native().PLATFORMS)
    if platforms is None:
        return known
    platforms = tuple(dict.fromkeys(platforms))
    unknown = [p for p in platforms if p not in known]
    if unknown or not platforms:
        raise BuildError(f"platforms {', '.join(unknown) or '(none given)'}: accepted {', '.join(known)}")
    return platforms


def _validated(fmu: Path) -> Path:
    problems = validate(fmu)
    if problems:
        raise BuildError(f"{fmu.name} does not validate:\n" + "\n".join(problems))
    return fmu


def _seat_description(kind: str) -> tuple[str, dict]:
    from lumbar_fmu.fmi.structure import COSIM_STEP

    return (f"{kind} seat: floor acceleration and occupant force in, seat-pan motion out",
            {"startTime": 0.0, "stopTime": 0.3, "stepSize": COSIM_STEP})


def _system_description(kind: str) -> tuple[str, dict]:
    return (f"LumbarSpine occupant on the {kind} seat, one monolithic solve (the seat is one more degree of "
            "freedom of the occupant's integrator): floor acceleration in, joint loads, injury risk and seat "
            "motion out", LUMBAR_SPINE_EXPERIMENT)


def native_spec(name: str):
    """What native_build needs to build ``name``: ``LumbarSpine``, a seat kind, or a seat-plus-
    occupant FMU (``system_name(kind)``)."""
    nb = _native()
    if name == "LumbarSpine":
        return nb.lumbar_spine(LUMBAR_SPINE_DESCRIPTION, LUMBAR_SPINE_EXPERIMENT)
    systems = {system_name(k): k for k in _kinds()}
    if name in systems:
        return nb.lumbar_spine_on_seat(systems[name], *_system_description(systems[name]))
    return nb.seat(name, *_seat_description(name))


def _kinds() -> tuple[str, ...]:
    from seats.parameters import KINDS

    return KINDS


def fmi_versions() -> tuple[str, ...]:
    """The FMI versions the native backend writes (each FMU as a twin: ``X.fmu`` FMI 2.0,
    ``X_fmi3.fmu`` FMI 3.0): one per C layer of ``native_build``."""
    return _native().FMI_VERSIONS


def check_fmi_version(backend: str, fmi_version: str) -> str:
    if fmi_version not in fmi_versions():
        raise BuildError(f"FMI version {fmi_version!r}: accepted {', '.join(fmi_versions())}")
    if fmi_version != "2.0" and backend != "native":
        raise BuildError(f"the {backend} backend writes FMI 2.0 only; FMI {fmi_version} FMUs come from the "
                         "native backend")
    return fmi_version


def build_lumbar_spine(out_dir, backend: str = "native", progress=None, fmi_version: str = "2.0",
                       platforms: tuple[str, ...] | None = None) -> Path:
    """Write ``LumbarSpine.fmu`` (FMI 2.0) or ``LumbarSpine_fmi3.fmu`` (FMI 3.0, native only) into
    ``out_dir`` with ``backend`` (``BACKENDS``); native: binaries for ``platforms`` (``PLATFORMS``,
    default all)."""
    from lumbar_fmu.fmi.variables import lumbar_spine_variables

    check_fmi_version(check_backend(backend), fmi_version)
    if backend == "native":
        platforms = check_platforms(platforms)
        _prepare_native_in_parallel(progress or (lambda message: None), seats=(), platforms=platforms)
        return _validated(_native().build_native(native_spec("LumbarSpine"), Path(out_dir), progress,
                                                 platforms, fmi_version=fmi_version))
    return build_fmu("LumbarSpine", LUMBAR_SPINE_DESCRIPTION, ("lumbar_fmu.fmi.occupant", "OccupantFmuCore",
                                                               "OccupantFmuCore"),
                     Path(out_dir), lumbar_spine_variables(), LUMBAR_SPINE_EXPERIMENT)


def build_seat(kind: str, out_dir, backend: str = "native", progress=None, fmi_version: str = "2.0",
               platforms: tuple[str, ...] | None = None) -> Path:
    """Write the seat FMU of ``kind`` (``lumbar_fmu.fmi.variables.MODEL_IDENTIFIERS``; FMI 3.0:
    ``<identifier>_fmi3.fmu``) into ``out_dir``."""
    from lumbar_fmu.fmi.variables import MODEL_IDENTIFIERS, seat_variables

    check_fmi_version(check_backend(backend), fmi_version)
    if backend == "native":
        return _validated(_native().build_native(native_spec(kind), Path(out_dir), progress,
                                                 check_platforms(platforms), fmi_version=fmi_version))
    description, experiment = _seat_description(kind)
    return build_fmu(MODEL_IDENTIFIERS[kind], description, ("lumbar_fmu.fmi.seat", "seat_core",
                                                            f"seat_core({kind!r})"),
                     Path(out_dir), seat_variables(kind), experiment)


def build_system(kind: str, out_dir, progress=None, fmi_version: str = "2.0",
                 platforms: tuple[str, ...] | None = None) -> Path:
    """Write the seat-plus-occupant FMU of seat ``kind`` (``LumbarSpine<Seat>.fmu``; FMI 3.0:
    ``LumbarSpine<Seat>_fmi3.fmu``), native, into ``out_dir``: the monolithic solve of
    ``run(..., seat=kind)`` behind one FMI interface, the floor acceleration in."""
    check_fmi_version("native", fmi_version)
    return _validated(_native().build_native(native_spec(system_name(kind)), Path(out_dir), progress,
                                             check_platforms(platforms), fmi_version=fmi_version))


def prepare_native(jobs: list[tuple[str, str]], platforms: tuple[str, ...] | None = None) -> None:
    """Fill the native build's cache: ``jobs`` of (a ``native_spec`` name, ``objects`` or ``data``;
    or ``linker``: zig's C runtimes). ``build_all`` runs this in a second process beside the
    compiles of its own share."""
    nb = _native()
    key = nb.source_hash()
    for name, part in jobs:
        if part == "linker":
            nb.warm_linker(check_platforms(platforms))
        elif part == "objects":
            nb.engine_objects(native_spec(name), key, lambda message: None, check_platforms(platforms))
        else:
            nb.model_data(native_spec(name), key, lambda message: None)


def _prepare_native_in_parallel(say, seats: tuple[str, ...], systems: tuple[str, ...] = (),
                                platforms: tuple[str, ...] | None = None) -> None:
    """Compile the LumbarSpine engine (and half of the seat-plus-occupant ones of ``systems``) here
    while a second process makes the rest of what the native build caches (the model data, zig's C
    runtimes, the engines of ``seats`` and the other systems): two cores, about half the time of a
    cold build."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    nb = _native()
    key = nb.source_hash()
    names = [system_name(k) for k in systems]
    here = [("LumbarSpine", "objects")] + [(n, "objects") for n in names[:len(names) // 2]]
    side = ([("LumbarSpine", "data")] + [(n, "data") for n in names]
            + [(k, part) for k in seats for part in ("objects", "data")]
            + [(n, "objects") for n in names[len(names) // 2:]])
    platforms = check_platforms(platforms)
    if all(nb.is_cached(native_spec(name), key, part, platforms) for name, part in here + side):
        return
    say("the engines and the model data, in two processes (once per version, then cached)")
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        other = pool.submit(_prepare_entry(), [("zig", "linker")] + side, platforms)
        for name, _ in here:
            nb.engine_objects(native_spec(name), key, say, platforms)
        other.result()


def _prepare_entry():
    """``prepare_native`` as a spawned process can import it (this module is loaded by path)."""
    from lumbar_fmu.fmi import build

    return build.prepare_native


def build_all(out_dir, progress=None, backend: str = "native", platforms: tuple[str, ...] | None = None) -> list[Path]:
    """Every FMU of the project: LumbarSpine.fmu, the seat FMUs, their FMI 3.0 twins
    (``*_fmi3.fmu``, native backend), the seat-plus-occupant FMUs (``LumbarSpine<Seat>.fmu`` and
    their twins, native backend: one monolithic solve each), and for each seat the system that
    couples its FMU to LumbarSpine.fmu as an OSP system structure
    (``cosim/<seat>/OspSystemStructure.xml``) and as an SSP 1.0 package (``ssp/LumbarSpine<Seat>.ssp``:
    the FMUs, the connections and the M50 relaxed parameter sets), both from one description
    (``structure.seat_occupant``). Native binaries for ``platforms`` (default all of
    ``PLATFORMS``). ``progress(message)`` is told of each step."""
    from lumbar_fmu.fmi.structure import seat_occupant
    from seats.parameters import KINDS

    say = progress or (lambda message: None)
    out_dir = Path(out_dir)
    native = check_backend(backend) == "native"
    if native:
        platforms = check_platforms(platforms)
        _prepare_native_in_parallel(say, KINDS, KINDS, platforms)
    versions = fmi_versions() if native else ("2.0",)
    paths = []
    for version in versions:
        say(f"LumbarSpine FMU, FMI {version} ({backend})")
        paths.append(build_lumbar_spine(out_dir, backend, progress, version, platforms))
        for k in KINDS:
            say(f"seat FMU: {k}, FMI {version} ({backend})")
            paths.append(build_seat(k, out_dir, backend, progress, version, platforms))
        for k in KINDS if native else ():
            say(f"seat-plus-occupant FMU: LumbarSpine on the {k} seat, FMI {version} (native, monolithic)")
            paths.append(build_system(k, out_dir, progress, version, platforms))
    for k in KINDS:
        system = seat_occupant(k, out_dir, parameters=_system_parameters(k))
        paths.append(system.write_osp(out_dir / "cosim" / k / "OspSystemStructure.xml"))
        say(f"SSP package: LumbarSpine + {k} seat")
        paths.append(write_ssp(system, out_dir / "ssp" / f"{system_name(k)}.ssp"))
    return paths


def _system_parameters(kind: str) -> dict:
    """The parameter sets of our seat + occupant systems: the M50 relaxed occupant on the seat's
    defaults (what ``lumbar-fmu cosim`` runs by default)."""
    from lumbar_fmu.fmi.cosim import system_parameters

    return system_parameters(kind, "M50", "relaxed")


def write_ssp(system, path: Path) -> Path:
    """Write ``system`` as an SSP package, checked by ``check_ssp``."""
    from lumbar_fmu.fmi.ssp import write_ssp as write

    return check_ssp(write(system, path))


def check_ssp(path: Path) -> Path:
    """``path``, once fmpy's SSP reader has read it with schema validation."""
    from fmpy.ssp.ssd import read_ssd

    try:
        read_ssd(str(path), validate=True)
    except Exception as exc:  # fmpy raises lxml's errors or bare Exceptions
        Path(path).unlink(missing_ok=True)
        raise BuildError(f"{Path(path).name} does not validate against the SSP 1.0 schema: {exc}") from None
    return Path(path)


def build_seat_fmu_ssp(seat_fmu, out_dir, mapping=None, subject: str = "M50", activation: str = "relaxed",
                       seat_params: dict | None = None, progress=None) -> Path:
    """``lumbar-fmu build --ssp-with SEAT.fmu``: the SSP package coupling a user's seat FMU to
    LumbarSpine.fmu (built into ``out_dir`` first when it is not there), its ports mapped by
    ``mapping`` and checked (``lumbar_fmu.fmi.byo_seat``): ``ssp/<seat model>LumbarSpine.ssp``."""
    from lumbar_fmu.fmi.cosim import seat_fmu_ssp
    from lumbar_fmu.fmi.ssp import ports_of

    out_dir = Path(out_dir)
    if not (out_dir / "LumbarSpine.fmu").is_file():
        (progress or (lambda message: None))("LumbarSpine FMU, FMI 2.0 (native)")
        build_lumbar_spine(out_dir, "native", progress)
    model = ports_of(seat_fmu)[1]
    name = "".join(ch for ch in model if ch.isalnum() or ch in "_-") or "Seat"
    path, _ = seat_fmu_ssp(seat_fmu, out_dir / "ssp" / f"{name}LumbarSpine.ssp", subject, activation,
                           mapping=mapping, fmu_dir=out_dir, seat_params=seat_params)
    return check_ssp(path)


def system_name(kind: str) -> str:
    """modelIdentifier of the seat-plus-occupant FMU of seat ``kind`` (and the name of its SSP)."""
    from lumbar_fmu.fmi.variables import SYSTEM_IDENTIFIERS

    return SYSTEM_IDENTIFIERS[kind]
