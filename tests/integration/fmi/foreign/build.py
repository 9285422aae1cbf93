"""Build the foreign seat FMU (``pan_seat.c``, plain C, FMI 2.0 co-simulation) with
``python -m ziglang cc``, its model description written here, its ports in g, kN and mm."""
from __future__ import annotations

import subprocess
import sys
import tempfile
import uuid
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

import fmpy

HERE = Path(__file__).resolve().parent
#: the units of the foreign seat's ports, with their definitions (SI value = factor x value)
UNITS = {"g": ({"m": "1", "s": "-2"}, "9.80665"), "kN": ({"kg": "1", "m": "1", "s": "-2"}, "1000.0"),
         "mm": ({"m": "1"}, "0.001"), "kg": ({"kg": "1"}, None), "N/m": ({"kg": "1", "s": "-2"}, None),
         "N.s/m": ({"kg": "1", "s": "-1"}, None)}
#: name -> (value reference, causality, unit, start) as pan_seat.c numbers them
PORTS = {"base_acc": (0, "input", "g", 0.0), "occupant_load": (1, "input", "kN", 0.0),
         "pan_acc": (2, "output", "g", None), "pan_disp": (3, "output", "mm", None),
         "mass": (4, "parameter", "kg", 10.0), "stiffness": (5, "parameter", "N/m", 20000.0),
         "damping": (6, "parameter", "N.s/m", 400.0), "preload": (7, "parameter", "kN", 0.6)}


def model_description(units: bool = True) -> bytes:
    """The seat's modelDescription.xml (``units`` off: no units at all)."""
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": "PanSeat", "guid": "{" + str(uuid.uuid4()) + "}",
        "description": "single-DOF sprung seat pan (test FMU from a different source)",
        "generationTool": "lumbar-fmu tests (hand-written C)", "variableNamingConvention": "flat",
        "numberOfEventIndicators": "0"})
    ET.SubElement(root, "CoSimulation", {"modelIdentifier": "PanSeat",
                                         "canHandleVariableCommunicationStepSize": "true"})
    if units:
        ud = ET.SubElement(root, "UnitDefinitions")
        for name, (base, factor) in UNITS.items():
            attrs = dict(base)
            if factor:
                attrs["factor"] = factor
            ET.SubElement(ET.SubElement(ud, "Unit", {"name": name}), "BaseUnit", attrs)
    mv = ET.SubElement(root, "ModelVariables")
    for name, (vr, causality, unit, start) in PORTS.items():
        attrs = {"name": name, "valueReference": str(vr), "causality": causality}
        attrs["variability"] = "fixed" if causality == "parameter" else "continuous"
        if causality == "output":
            attrs["initial"] = "calculated"
        sv = ET.SubElement(mv, "ScalarVariable", attrs)
        real = {"start": repr(start)} if start is not None else {}
        if units:
            real["unit"] = unit
        ET.SubElement(sv, "Real", real)
    ms = ET.SubElement(root, "ModelStructure")
    outs = ET.SubElement(ms, "Outputs")
    init = ET.SubElement(ms, "InitialUnknowns")
    for name, (_, causality, _, _) in PORTS.items():
        if causality == "output":
            ET.SubElement(outs, "Unknown", {"index": str(list(PORTS).index(name) + 1)})
            ET.SubElement(init, "Unknown", {"index": str(list(PORTS).index(name) + 1)})
    return ET.tostring(root, encoding="utf-8", xml_declaration=True)


def build_pan_seat(dest: Path, units: bool = True) -> Path:
    """``PanSeat.fmu`` in ``dest`` (FMI 2.0 co-simulation, linux64), its ports in g, kN and mm
    (``units``: declared in its UnitDefinitions; off: no units at all)."""
    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    headers = Path(fmpy.__file__).parent / "c-code"
    with tempfile.TemporaryDirectory() as tmp:
        lib = Path(tmp) / "PanSeat.so"
        subprocess.run([sys.executable, "-m", "ziglang", "cc", "-target", "x86_64-linux-gnu", "-shared", "-fPIC",
                        "-O2", "-I", str(headers), str(HERE / "pan_seat.c"), "-o", str(lib), "-lm"],
                       check=True, capture_output=True, text=True)
        fmu = dest / "PanSeat.fmu"
        with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("modelDescription.xml", model_description(units))
            z.write(lib, "binaries/linux64/PanSeat.so")
            z.write(HERE / "pan_seat.c", "sources/pan_seat.c")
    return fmu
