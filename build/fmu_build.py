"""Build logic of the FMUs: stage the package, run pythonfmu, post-process modelDescription.xml.

pythonfmu 0.7 writes no units, no InitialUnknowns, no min/max and no DefaultExperiment, so its FMUs
fail ``fmpy validate``. ``finish_model_description`` adds them from the package's variable table
(``lumbar_fmu.interface``), and ``build_lumbar_spine`` checks the result with
``fmpy.validation.validate_fmu``: a build that does not validate with zero messages fails.
"""
from __future__ import annotations

import shutil
import tempfile
import zipfile
from pathlib import Path
from xml.dom.minidom import parseString
from xml.etree import ElementTree as ET

HERE = Path(__file__).resolve().parent

#: Python packages the FMU needs at run time (for ``pythonfmu deploy``): resources/requirements.txt.
RUNTIME_REQUIREMENTS = ("numpy>=1.26", "scipy>=1.11", "numba>=0.59")


class BuildError(RuntimeError):
    """The FMU could not be built or does not validate."""


def _stage_package(dest: Path) -> Path:
    import lumbar_fmu

    src = Path(lumbar_fmu.__file__).resolve().parent
    pkg = dest / "lumbar_fmu"
    shutil.copytree(src, pkg, ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "*.nbi", "*.nbc",
                                                             "_build"))
    (pkg / "VERSION").write_text(lumbar_fmu.__version__ + "\n", encoding="utf-8")
    return pkg


def finish_model_description(fmu: Path, variables, generation_tool: str,
                             default_experiment: dict) -> None:
    """Rewrite ``modelDescription.xml`` of ``fmu`` so that it validates cleanly.

    ``variables`` is the FMU's variable table (``lumbar_fmu.interface.Variable`` rows). Adds
    UnitDefinitions, a unit on every Real, descriptions, min/max, ModelStructure/InitialUnknowns, a
    DefaultExperiment and the generation tool.
    """
    from lumbar_fmu.interface import UNITS

    with zipfile.ZipFile(fmu) as z:
        entries = {n: z.read(n) for n in z.namelist()}
    root = ET.fromstring(entries["modelDescription.xml"])
    root.set("generationTool", generation_tool)
    table = {v.name: v for v in variables}

    # UnitDefinitions right after CoSimulation (FMI 2.0 element order)
    for old in root.findall("UnitDefinitions"):
        root.remove(old)
    units = ET.Element("UnitDefinitions")
    used = sorted({v.unit for v in variables if v.type == "Real"})
    for name in used:
        u = ET.SubElement(units, "Unit", {"name": name})
        ET.SubElement(u, "BaseUnit", {k: str(e) for k, e in UNITS[name].items()})
    children = list(root)
    cs = root.find("CoSimulation")
    root.insert(children.index(cs) + 1, units)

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

    xml = parseString(ET.tostring(root, "utf-8")).toprettyxml(indent="  ", encoding="UTF-8")
    entries["modelDescription.xml"] = xml
    tmp = fmu.with_suffix(".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in entries.items():
            z.writestr(name, data)
    tmp.replace(fmu)


def validate(fmu: Path) -> list[str]:
    """Messages of ``fmpy.validation.validate_fmu`` (empty when the FMU is clean)."""
    from fmpy.validation import validate_fmu

    return list(validate_fmu(str(fmu)))


def build_fmu(script: Path, out_dir: Path, variables, default_experiment: dict,
              extra_files: dict[str, str] | None = None) -> Path:
    """Build one FMU from an entry ``script`` with the package bundled, then finish and validate it."""
    from pythonfmu.builder import FmuBuilder
    from pythonfmu import __version__ as pythonfmu_version

    import lumbar_fmu

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="lumbar_fmu_build_") as tmp:
        tmp = Path(tmp)
        staged_script = tmp / script.name
        shutil.copy2(script, staged_script)
        pkg = _stage_package(tmp)
        req = tmp / "requirements.txt"
        req.write_text("\n".join(RUNTIME_REQUIREMENTS) + "\n", encoding="utf-8")
        files = [pkg, req]
        for name, text in (extra_files or {}).items():
            p = tmp / name
            p.write_text(text, encoding="utf-8")
            files.append(p)
        fmu = FmuBuilder.build_FMU(staged_script, dest=out_dir, project_files=files,
                                   canGetAndSetFMUstate=True, canSerializeFMUstate=True)
    fmu = Path(fmu)
    finish_model_description(fmu, variables,
                             f"lumbar-fmu {lumbar_fmu.__version__} (PythonFMU {pythonfmu_version})",
                             default_experiment)
    problems = validate(fmu)
    if problems:
        raise BuildError(f"{fmu.name} does not validate:\n" + "\n".join(problems))
    return fmu


def build_lumbar_spine(out_dir) -> Path:
    """Write ``LumbarSpine.fmu`` into ``out_dir``."""
    from lumbar_fmu.interface import lumbar_spine_variables

    return build_fmu(HERE / "lumbar_spine_fmu.py", Path(out_dir), lumbar_spine_variables(),
                     {"startTime": 0.0, "stopTime": 0.3, "stepSize": 0.001})


def build_all(out_dir) -> list[Path]:
    """Every FMU of the project."""
    return [build_lumbar_spine(out_dir)]
