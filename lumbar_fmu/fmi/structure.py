"""The one description of a seat-plus-occupant system: which FMUs, which connections, which step,
which parameters.

``lumbar-fmu build`` writes it as an OSP system structure (``to_osp_xml``), as an SSP 1.0 package
(``ssp.write_ssp``) and as the nested FMU's connection table (``build/fmu_build.py``); the
co-simulation (``cosim``) takes the same description as data, never by parsing a file back.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from xml.etree import ElementTree as ET

from ..parameters.anatomy import CONTRACT_JOINTS
from .variables import MODEL_IDENTIFIERS

#: recommended communication step of the seat-occupant co-simulation (s): docs/seats.md, "Co-simulation step"
COSIM_STEP = 1e-4
#: the longest communication step of each seat's co-simulation that stays stable and within 1 % of
#: the monolithic solve in T12/L1 peak force (s), measured by tools/cosim_step_limits.py over the
#: FAA 27.562, FAA 25.562 and 12 g / 50 ms pulses (worst of the three, M50 relaxed):
#: rigid 0.10 % at 2 ms (0.97 % at 5 ms); cushion 0.16 % at 0.1 ms, its 1 kg top unstable at 0.2 ms;
#: stroking 0.57 % at 1 ms (1.22 % at 2 ms); suspension 0.59 % at 0.2 ms (1.07 % at 0.5 ms)
MAX_COSIM_STEP = {"rigid": 2e-3, "cushion": 1e-4, "stroking": 1e-3, "suspension": 2e-4}
OSP_NAMESPACE = "http://opensimulationplatform.com/MSMI/OSPSystemStructure"


@dataclass(frozen=True)
class Connection:
    """An output of one component feeding an input of another: input = factor x output + offset
    (a unit conversion; 1 and 0 when both ports share a unit)."""

    source: str  # component name
    output: str
    target: str
    input: str
    factor: float = 1.0
    offset: float = 0.0

    @property
    def converts(self) -> bool:
        return self.factor != 1.0 or self.offset != 0.0


@dataclass(frozen=True)
class SystemPort:
    """A connector of the system itself, its interface to a host or to a larger system that embeds
    it: an input feeds ``component.connector`` (the component's value = factor x the system's +
    offset, a unit conversion), an output is fed by it (factor 1)."""

    name: str
    kind: str  # input or output
    type: str  # Real, Integer, Boolean
    unit: str | None
    component: str
    connector: str
    factor: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class SystemStructure:
    """Components (name -> FMU path), connections and the communication step (s)."""

    components: dict[str, Path]
    connections: tuple[Connection, ...]
    step: float = COSIM_STEP
    #: free inputs of the system: (component, input) fed by the host, e.g. the floor acceleration
    free_inputs: tuple[tuple[str, str], ...] = field(default_factory=tuple)
    description: str = ""
    #: the free input the floor pulse drives: (component, input, factor, offset), the input taking
    #: (a - offset) / factor for a floor acceleration a in m/s2 (factor 1, offset 0: the input is in m/s2)
    floor: tuple[str, str, float, float] | None = None
    #: parameter values per component (name -> value), bound as the SSP's parameter sets
    parameters: dict[str, dict[str, object]] = field(default_factory=dict)
    #: default stop time of the system's experiment (s)
    stop_time: float = 0.3
    #: a user's seat's outputs reported under our names (seat.z, seat.force): name -> (its
    #: connector, factor, offset), SI value = factor x value + offset
    reported: dict[str, tuple[str, float, float]] = field(default_factory=dict)
    #: the system's own connectors (an SSP's system connectors): its floor inputs and the outputs a
    #: user reads, each wired to one component's port
    interface: tuple[SystemPort, ...] = ()

    def system_input(self, name: str) -> SystemPort | None:
        """The system's input connector ``name``, if it has one."""
        return next((p for p in self.interface if p.kind == "input" and p.name == name), None)

    def to_osp_xml(self, relative_to: Path | None = None) -> str:
        """The OSP system structure (``OspSystemStructure.xml``); FMU sources relative to the
        folder ``relative_to`` when given, else absolute."""
        ET.register_namespace("", OSP_NAMESPACE)
        root = ET.Element(f"{{{OSP_NAMESPACE}}}OspSystemStructure", {"version": "0.1"})
        ET.SubElement(root, f"{{{OSP_NAMESPACE}}}StartTime").text = "0.0"
        ET.SubElement(root, f"{{{OSP_NAMESPACE}}}BaseStepSize").text = repr(self.step)
        ET.SubElement(root, f"{{{OSP_NAMESPACE}}}Algorithm").text = "fixedStep"
        sims = ET.SubElement(root, f"{{{OSP_NAMESPACE}}}Simulators")
        for name, path in self.components.items():
            src = Path(path).resolve()
            if relative_to is not None:
                src = Path(_relative(src, Path(relative_to).resolve()))
            ET.SubElement(sims, f"{{{OSP_NAMESPACE}}}Simulator",
                          {"name": name, "source": src.as_posix(), "stepSize": repr(self.step)})
        cons = ET.SubElement(root, f"{{{OSP_NAMESPACE}}}Connections")
        for c in self.connections:
            if c.converts:
                raise ValueError(f"the connection {c.source}.{c.output} -> {c.target}.{c.input} converts units, "
                                 "which an OSP system structure cannot say: write the system as SSP")
            vc = ET.SubElement(cons, f"{{{OSP_NAMESPACE}}}VariableConnection")
            ET.SubElement(vc, f"{{{OSP_NAMESPACE}}}Variable", {"simulator": c.source, "name": c.output})
            ET.SubElement(vc, f"{{{OSP_NAMESPACE}}}Variable", {"simulator": c.target, "name": c.input})
        ET.indent(root)
        comment = f"<!-- {self.description} -->\n" if self.description else ""
        return ('<?xml version="1.0" encoding="UTF-8"?>\n' + comment
                + ET.tostring(root, encoding="unicode") + "\n")

    def write_osp(self, path: Path, relative: bool = True) -> Path:
        """Write ``to_osp_xml`` to ``path`` (FMU sources relative to its folder when ``relative``)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.to_osp_xml(path.parent if relative else None), encoding="utf-8")
        return path


def _relative(target: Path, start: Path) -> str:
    return os.path.relpath(target, start)


#: the occupant's outputs a seat-plus-occupant system gives its host: (name, type, unit)
OCCUPANT_SYSTEM_OUTPUTS = tuple((f"{j}.Fz", "Real", "N") for j in CONTRACT_JOINTS) + (
    ("T12L1.Fz_peak", "Real", "N"), ("risk.T12L1", "Real", "1"), ("DRIz", "Real", "1"),
    ("lumbar_load_peak", "Real", "N"), ("valid", "Boolean", None))
#: the seat's outputs a system gives where the seat has them: (name, type, unit)
SEAT_SYSTEM_OUTPUTS = (("stroke_used", "Real", "m"), ("energy_absorbed", "Real", "J"))


def system_interface(seat_floor: tuple[str, float, float], seat_outputs: dict[str, str]) -> tuple[SystemPort, ...]:
    """A seat-plus-occupant system's connectors: ``floor.az`` (m/s2) to the seat's floor input
    ``seat_floor`` = (connector, factor, offset: its value = factor x floor.az + offset), ``floor.ax``
    to the occupant's seat.ax, the occupant's ``OCCUPANT_SYSTEM_OUTPUTS`` and the seat's outputs
    ``seat_outputs`` (our name -> the seat's connector)."""
    connector, factor, offset = seat_floor
    ports = [SystemPort("floor.az", "input", "Real", "m/s2", "seat", connector, factor, offset),
             SystemPort("floor.ax", "input", "Real", "m/s2", "occupant", "seat.ax")]
    ports += [SystemPort(n, "output", t, u, "occupant", n) for n, t, u in OCCUPANT_SYSTEM_OUTPUTS]
    units = {n: (t, u) for n, t, u in SEAT_SYSTEM_OUTPUTS}
    ports += [SystemPort(n, "output", *units[n], "seat", c) for n, c in seat_outputs.items()]
    return tuple(ports)


def seat_occupant(kind: str, fmu_dir: Path, step: float = COSIM_STEP,
                  parameters: dict[str, dict[str, object]] | None = None) -> SystemStructure:
    """The seat FMU of ``kind`` and LumbarSpine.fmu (both in ``fmu_dir``): seat.az -> seat.az,
    seat.Fz -> occupant.Fz; the system's connectors (``system_interface``) feed the floor's
    accelerations to the seat's floor.az and the occupant's seat.ax and give the loads, the risk and
    the seat's stroke. ``parameters``: per component (``seat``, ``occupant``) the values its
    parameter set binds."""
    seat = MODEL_IDENTIFIERS[kind]
    d = Path(fmu_dir)
    stroke = {n: n for n, _, _ in SEAT_SYSTEM_OUTPUTS} if kind == "stroking" else {}
    return SystemStructure(
        {"seat": d / f"{seat}.fmu", "occupant": d / "LumbarSpine.fmu"},
        (Connection("seat", "seat.az", "occupant", "seat.az"),
         Connection("occupant", "seat.Fz", "seat", "occupant.Fz")),
        step, free_inputs=(("seat", "floor.az"), ("occupant", "seat.ax")),
        description=f"{seat} (the {kind} seat) coupled to LumbarSpine (the occupant), written by "
                    "lumbar-fmu build. The system's inputs floor.az and floor.ax are the floor's accelerations "
                    "(m/s2), its outputs the loads and risk.",
        floor=("seat", "floor.az", 1.0, 0.0), parameters=parameters or {},
        interface=system_interface(("floor.az", 1.0, 0.0), stroke))
