"""SSP 1.0 packages (``lumbar-fmu build``: ``ssp/LumbarSpine<Seat>.ssp``): fmpy's SSP reader takes
them (schema-valid), libcosim loads and runs them with their parameter sets, and they give the OSP
path's numbers and the monolithic solve's; ``cosim --ssp`` runs an SSP that is not ours too."""
from __future__ import annotations

import json
import subprocess
import sys
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

import pytest

from lumbar_fmu.errors import CosimError
from lumbar_fmu.experiments.seated import run
from lumbar_fmu.fmi.cosim import cosim, cosim_ssp, static_seat_force
from lumbar_fmu.fmi.ssp import SSD_NAME, parameter_set, read_ssp
from seats.parameters import KINDS

PULSE = "faa-27.562-b1"


def ssp_of(fmu_dir: Path, kind: str) -> Path:
    return fmu_dir / "ssp" / f"LumbarSpine{kind.capitalize()}.ssp"


@pytest.fixture(scope="module")
def monolithic():
    return {k: run(PULSE, seat=k).to_json() for k in KINDS}


@pytest.mark.parametrize("kind", KINDS)
def test_fmpy_reads_every_ssp(fmu_dir, kind):
    from fmpy.ssp.ssd import read_ssd

    path = ssp_of(fmu_dir, kind)
    ssd = read_ssd(str(path), validate=True)  # the SSP 1.0 schemas
    comps = {c.name: c.source for c in ssd.system.elements}
    assert comps == {"seat": f"resources/{'Seat' + kind.capitalize()}.fmu", "occupant": "resources/LumbarSpine.fmu"}
    links = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    assert links == {("seat", "seat.az", "occupant", "seat.az"), ("occupant", "seat.Fz", "seat", "occupant.Fz")}
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
    assert {SSD_NAME, "resources/occupant.ssv", "resources/seat.ssv", "resources/LumbarSpine.fmu"} <= names
    # the parameter sets bind the subject, the activation and the seat's parameters
    system = read_ssp(path)
    assert system.parameters["occupant"] == {"subject": 1, "activation": 1, "muscles": True}
    seat = system.parameters["seat"]
    assert seat["occupant_static_load"] == pytest.approx(static_seat_force("M50", "relaxed"), rel=1e-12)
    assert seat["extrapolate_occupant_force"] is True and len(seat) >= 3
    assert system.floor == ("seat", "floor.az", 1.0, 0.0) and system.step == 1e-4


@pytest.mark.parametrize("kind", KINDS)
def test_ssp_runs_in_libcosim_as_the_osp_path_and_the_monolithic_solve(fmu_dir, monolithic, kind):
    s = cosim_ssp(ssp_of(fmu_dir, kind), PULSE).to_json()
    o = cosim(PULSE, kind, fmu_dir=fmu_dir).to_json()
    ref = monolithic[kind]
    assert s["cosim"]["system"] == "ssp" and o["cosim"]["system"] == "osp"
    for joint in ("T12L1", "L5S1"):
        assert s["peak"][joint]["Fz"] == pytest.approx(o["peak"][joint]["Fz"], rel=0.005)
        assert s["peak"][joint]["Fz"] == pytest.approx(ref["peak"][joint]["Fz"], rel=0.02)
    assert s["DRIz"] == pytest.approx(ref["DRIz"], rel=0.02)
    assert s["subject"] == "M50" and s["activation"] == "relaxed" and s["seat"]["name"] == kind


def _edit(src: Path, dest: Path, edit) -> Path:
    """A copy of the SSP ``src`` with ``edit(name, data) -> data`` applied to each member."""
    with zipfile.ZipFile(src) as z, zipfile.ZipFile(dest, "w") as out:
        for name in z.namelist():
            data = edit(name, z.read(name))
            if data is not None:
                out.writestr(name, data)
    return dest


def test_libcosim_applies_the_parameter_sets(fmu_dir, tmp_path):
    # rebind the occupant to the F85 subject, tensed, and its static load on the seat: libcosim
    # applies the SSV files itself (cosim_ssp sets nothing), and the result is the OSP path's
    f85 = {"subject": 3, "activation": 2, "muscles": True}
    src = ssp_of(fmu_dir, "suspension")
    load = static_seat_force("F85", "tensed")
    seat = {**read_ssp(src).parameters["seat"], "occupant_static_load": load}
    sets = {"resources/occupant.ssv": parameter_set("occupant", f85), "resources/seat.ssv": parameter_set("seat", seat)}
    path = _edit(src, tmp_path / "f85.ssp", sets.get)
    assert read_ssp(path).parameters["seat"]["occupant_static_load"] == pytest.approx(load)
    s = cosim_ssp(path, PULSE).to_json()
    o = cosim(PULSE, "suspension", "F85", "tensed", fmu_dir=fmu_dir).to_json()
    assert s["subject"] == "F85" and s["activation"] == "tensed"
    assert s["peak"]["T12L1"]["Fz"] == pytest.approx(o["peak"]["T12L1"]["Fz"], rel=1e-9)
    m50 = cosim_ssp(src, PULSE).to_json()["peak"]["T12L1"]["Fz"]
    assert abs(s["peak"]["T12L1"]["Fz"] / m50 - 1) > 0.05  # measured 7 %: another occupant
    # and an override from the caller wins over the package's binding
    back = cosim_ssp(path, PULSE, subject="M50", activation="relaxed").to_json()
    assert back["peak"]["T12L1"]["Fz"] == pytest.approx(m50, rel=1e-9)


def test_a_users_ssp_without_our_annotation(fmu_dir, tmp_path):
    # a system another tool wrote: no lumbar-fmu annotation, other component names; the floor is
    # the one unconnected input named floor.az, or the one --floor names
    def edit(name, data):
        if name != SSD_NAME:
            return data
        root = ET.fromstring(data)
        ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
        system = root.find("ssd:System", ns)
        system.remove(system.find("ssd:Annotations", ns))
        text = ET.tostring(root, encoding="unicode").replace('"seat"', '"bucket"').replace('"occupant"', '"pilot"')
        return text.encode()

    path = _edit(ssp_of(fmu_dir, "rigid"), tmp_path / "theirs.ssp", edit)
    assert read_ssp(path).floor is None
    a = cosim_ssp(path, "halfsine:10g:50ms").to_json()
    b = cosim_ssp(path, "halfsine:10g:50ms", floor="bucket.floor.az").to_json()
    ours = cosim_ssp(ssp_of(fmu_dir, "rigid"), "halfsine:10g:50ms").to_json()
    assert a["peak"]["T12L1"]["Fz"] == b["peak"]["T12L1"]["Fz"] == pytest.approx(ours["peak"]["T12L1"]["Fz"],
                                                                                 rel=1e-12)
    with pytest.raises(CosimError, match="bucket has no input 'nowhere'"):
        cosim_ssp(path, floor="bucket.nowhere")


def test_bad_ssp_files_are_refused_clearly(fmu_dir, tmp_path):
    with pytest.raises(CosimError, match="no such SSP file"):
        cosim_ssp(tmp_path / "missing.ssp")
    junk = tmp_path / "junk.ssp"
    junk.write_bytes(b"not a zip")
    with pytest.raises(CosimError, match="not an SSP package"):
        cosim_ssp(junk)
    no_occupant = _edit(ssp_of(fmu_dir, "rigid"), tmp_path / "seat_only.ssp",
                        lambda name, data: data.replace(b"resources/LumbarSpine.fmu", b"resources/SeatRigid.fmu")
                        if name == SSD_NAME else data)
    with pytest.raises(CosimError, match="0 LumbarSpine components"):
        cosim_ssp(no_occupant)
    # FMI 3.0 FMUs in an SSP: libcosim cannot run them, and says so before it tries
    fmi3 = tmp_path / "fmi3.ssp"
    with zipfile.ZipFile(ssp_of(fmu_dir, "rigid")) as z, zipfile.ZipFile(fmi3, "w") as out:
        for name in z.namelist():
            if name == "resources/LumbarSpine.fmu":
                out.write(fmu_dir / "LumbarSpine_fmi3.fmu", name)
            else:
                out.writestr(name, z.read(name))
    with pytest.raises(CosimError, match=r"libcosim runs FMI 1.0 and 2.0 FMUs; the system holds occupant"):
        cosim_ssp(fmi3)
    # a binding of a name the FMU does not have is refused, not dropped
    typo = _edit(ssp_of(fmu_dir, "rigid"), tmp_path / "typo.ssp",
                 lambda name, data: parameter_set("occupant", {"subjekt": 3}) if name == "resources/occupant.ssv"
                 else data)
    with pytest.raises(CosimError, match=r"binds occupant.subjekt, which occupant's FMU \(LumbarSpine.fmu\) has no"):
        cosim_ssp(typo)


def test_cli_cosim_ssp_json_and_plot(fmu_dir, cli_env, tmp_path):
    png = tmp_path / "c.png"
    p = subprocess.run([sys.executable, "-m", "lumbar_fmu.cli", "cosim", "--ssp", str(ssp_of(fmu_dir, "stroking")),
                        "--pulse", "halfsine:8g:80ms", "--json", "--plot", str(png)],
                       capture_output=True, text=True, env=cli_env, timeout=300)
    assert p.returncode == 0, p.stderr
    j = json.loads(p.stdout)
    api = cosim("halfsine:8g:80ms", "stroking", fmu_dir=fmu_dir).to_json()
    assert j["cosim"]["system"] == "ssp" and j["seat"]["name"] == "stroking"
    assert j["peak"]["T12L1"]["Fz"] == pytest.approx(api["peak"]["T12L1"]["Fz"], rel=1e-9)
    assert png.read_bytes()[:4] == b"\x89PNG" and j["plot"] == str(png)
    bad = subprocess.run([sys.executable, "-m", "lumbar_fmu.cli", "cosim", "--ssp", str(tmp_path / "none.ssp")],
                         capture_output=True, text=True, env=cli_env, timeout=120)
    assert bad.returncode == 2 and "no such SSP file" in bad.stderr
