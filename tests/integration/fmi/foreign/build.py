"""Build the foreign seat FMU (pan_seat_slave.py) with pythonfmu and give its ports units."""
from __future__ import annotations

import shutil
import tempfile
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

HERE = Path(__file__).resolve().parent
#: the units of the foreign seat's ports, with their definitions (SI value = factor x value)
UNITS = {"g": ({"m": "1", "s": "-2"}, "9.80665"), "kN": ({"kg": "1", "m": "1", "s": "-2"}, "1000.0"),
         "mm": ({"m": "1"}, "0.001"), "kg": ({"kg": "1"}, None), "N/m": ({"kg": "1", "s": "-2"}, None),
         "N.s/m": ({"kg": "1", "s": "-1"}, None)}
PORT_UNITS = {"base_acc": "g", "occupant_load": "kN", "pan_acc": "g", "pan_disp": "mm", "mass": "kg",
              "stiffness": "N/m", "damping": "N.s/m", "preload": "kN"}


def build_pan_seat(dest: Path, units: bool = True) -> Path:
    """``PanSeat.fmu`` in ``dest`` (FMI 2.0 co-simulation, pythonfmu), its ports in g, kN and mm
    (``units``: declared in its UnitDefinitions; off: no units at all)."""
    from pythonfmu.builder import FmuBuilder

    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        script = Path(tmp) / "pan_seat_slave.py"
        shutil.copy2(HERE / "pan_seat_slave.py", script)
        fmu = Path(FmuBuilder.build_FMU(script, dest=dest))
    if units:
        with zipfile.ZipFile(fmu) as z:
            entries = {n: z.read(n) for n in z.namelist()}
        root = ET.fromstring(entries["modelDescription.xml"])
        ud = ET.Element("UnitDefinitions")
        for name, (base, factor) in UNITS.items():
            attrs = dict(base)
            if factor:
                attrs["factor"] = factor
            ET.SubElement(ET.SubElement(ud, "Unit", {"name": name}), "BaseUnit", attrs)
        root.insert(list(root).index(root.find("CoSimulation")) + 1, ud)
        for sv in root.find("ModelVariables"):
            if sv.get("name") in PORT_UNITS:
                sv.find("Real").set("unit", PORT_UNITS[sv.get("name")])
        entries["modelDescription.xml"] = ET.tostring(root, encoding="utf-8", xml_declaration=True)
        with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
            for name, data in entries.items():
                z.writestr(name, data)
    return fmu
