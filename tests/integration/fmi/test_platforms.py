"""Every native FMU for every platform: aarch64 Linux run for real under qemu-user against x86_64;
the macOS binaries (x86_64 and Apple silicon) checked as files, since no Mac is here: well-formed
Mach-O dylibs of the right architecture that need libSystem alone and export the FMI functions and
nothing else, linked from engine objects that are faithful retargetings of the Linux ones."""
from __future__ import annotations

import zipfile

import numpy as np
import pytest
from fmpy.validation import validate_fmu
from native_host import compile_host, qemu_aarch64, run_host, unzip

from lumbar_fmu.fmi.build import PLATFORMS

G = 9.80665
NEEDS_QEMU = pytest.mark.skipif(qemu_aarch64() is None, reason="qemu-aarch64 and an aarch64 glibc are not "
                                "installed (Debian qemu-user, libc6-arm64-cross; .ci/run installs them)")
#: FMI version -> platform -> binaries folder, as FMI 2.0.4 and FMI 3.0 name them
FOLDERS = {"2.0": {"linux64": "linux64", "win64": "win64", "darwin64": "darwin64", "aarch64-linux": "aarch64-linux",
                   "aarch64-darwin": "aarch64-darwin"},
           "3.0": {"linux64": "x86_64-linux", "win64": "x86_64-windows", "darwin64": "x86_64-darwin",
                   "aarch64-linux": "aarch64-linux", "aarch64-darwin": "aarch64-darwin"}}
SUFFIX = {"linux64": ".so", "win64": ".dll", "darwin64": ".dylib", "aarch64-linux": ".so", "aarch64-darwin": ".dylib"}
#: (FMU file, input, output, pulse amplitude m/s2, pulse duration s)
CASES = [("LumbarSpine.fmu", "seat.az", "T12L1.Fz", 10 * G, 0.05),
         ("LumbarSpine_fmi3.fmu", "seat.az", "T12L1.Fz", 10 * G, 0.05),
         ("SeatSuspension.fmu", "floor.az", "seat.z", 6 * G, 0.1),
         ("SeatSuspension_fmi3.fmu", "floor.az", "seat.z", 6 * G, 0.1)]
#: what a macOS dylib exports besides the FMI functions: the linker's own image-header symbols
MACHO_LINKER_SYMBOLS = {"__mh_dylib_header", "___dso_handle"}


def _native_build():
    from lumbar_fmu.fmi.build import _module

    return _module()._native()


def test_the_platform_list_is_the_builds():
    nb = _native_build()
    assert tuple(nb.PLATFORMS) == PLATFORMS
    assert nb.BINARY_FOLDERS == FOLDERS


@pytest.mark.parametrize("name", [c[0] for c in CASES] + ["LumbarSpineStroking.fmu", "SeatRigid_fmi3.fmu"])
def test_every_fmu_holds_every_platform_and_validates(fmu_dir, name):
    fmu = fmu_dir / name
    version = "3.0" if name.endswith("_fmi3.fmu") else "2.0"
    model = name[:-4]
    names = set(zipfile.ZipFile(fmu).namelist())
    for platform, folder in FOLDERS[version].items():
        assert f"binaries/{folder}/{model}{SUFFIX[platform]}" in names, (name, platform)
    assert validate_fmu(str(fmu)) == []


@NEEDS_QEMU
@pytest.mark.parametrize("name,inp,out,amplitude,duration", CASES)
def test_aarch64_linux_under_qemu_equals_x86_64(fmu_dir, tmp_path, name, inp, out, amplitude, duration):
    version = "3.0" if name.endswith("_fmi3.fmu") else "2.0"
    u = unzip(fmu_dir / name, tmp_path / "u")
    h, n = 1e-3, 200
    script = [f"instantiate a {u.guid} {u.resources_uri} 1", "setup 0", "enter", "exit",
              f"pulse {u.vr[inp]} {u.vr[out]} {h!r} {n} {amplitude!r} {duration!r}", "terminate", "free"]
    runs = {}
    for platform in ("linux64", "aarch64-linux"):
        host = compile_host(platform, tmp_path, version)
        r = run_host(host, u.library(platform), script, tmp_path, timeout=600)
        assert r.returncode == 0 and r.lines[-1] == "END", (platform, r.lines[-5:], r.stderr[-2000:])
        runs[platform] = np.array([float(v) for _, v in r.calls("out")])
        if platform == "aarch64-linux":
            assert any("aarch64" in line for line in r.log), r.log[:5]  # the aarch64 engine ran
    a, b = runs["aarch64-linux"], runs["linux64"]
    assert len(a) == len(b) == n
    assert np.ptp(b) > 0.1 * np.max(np.abs(b))  # the pulse moved the output
    assert float(np.max(np.abs(a - b)) / np.max(np.abs(b))) < 1e-9


def _macho(data: bytes):
    import lief

    binary = lief.parse(list(data))
    assert isinstance(binary, lief.MachO.Binary), type(binary)
    return binary


@pytest.mark.parametrize("name", ["LumbarSpine.fmu", "LumbarSpine_fmi3.fmu", "SeatStroking.fmu",
                                  "LumbarSpineSuspension_fmi3.fmu"])
@pytest.mark.parametrize("platform", ["darwin64", "aarch64-darwin"])
def test_macos_dylibs_are_well_formed_need_libsystem_alone_and_export_fmi_only(fmu_dir, name, platform):
    import lief

    version = "3.0" if name.endswith("_fmi3.fmu") else "2.0"
    model = name[:-4]
    z = zipfile.ZipFile(fmu_dir / name)
    binary = _macho(z.read(f"binaries/{FOLDERS[version][platform]}/{model}.dylib"))
    cpu = lief.MachO.Header.CPU_TYPE
    assert binary.header.cpu_type == (cpu.X86_64 if platform == "darwin64" else cpu.ARM64)
    assert binary.header.file_type == lief.MachO.Header.FILE_TYPE.DYLIB
    if platform == "aarch64-darwin":  # Apple silicon loads signed code only: zig signs it ad hoc
        assert binary.has_code_signature and list(binary.build_version.minos) == [11, 0, 0]
    else:
        assert list(binary.version_min.version) == [10, 13, 0]
    loads = [c.name for c in binary.commands if c.command == lief.MachO.LoadCommand.TYPE.LOAD_DYLIB]
    assert loads == ["/usr/lib/libSystem.B.dylib"], loads
    exported = {s.name for s in binary.exported_symbols}
    fmi = {s[1:] for s in exported - MACHO_LINKER_SYMBOLS}
    assert all(s.startswith("_") for s in exported)
    # exactly the FMI functions the Linux library exports
    elf = lief.parse(list(z.read(f"binaries/{FOLDERS[version]['linux64']}/{model}.so")))
    linux = {s.name for s in elf.exported_functions}
    assert fmi == linux and f"fmi{version[0]}DoStep" in fmi, sorted(fmi ^ linux)
    imported = {s.name for s in binary.imported_symbols}
    assert imported and not [s for s in imported if s.lstrip("_").startswith(("Py", "numba", "NRT"))], imported


@pytest.mark.parametrize("model", ["LumbarSpine", "rigid"])  # native_spec names: the occupant, a seat
def test_engine_objects_are_faithful_retargetings_of_the_linux_ones(fmu_dir, model):
    """The same entry points in every object, and between the two operating systems of one
    architecture the same literal pools (every floating-point constant the code loads), byte for
    byte."""
    import lief

    from lumbar_fmu.fmi.build import _module

    nb = _native_build()
    objects = nb.engine_objects(_module().native_spec(model), nb.source_hash(), lambda message: None)
    entries = {"linux64": None, "darwin64": None, "aarch64-linux": None, "aarch64-darwin": None}
    for platform in entries:
        paths, _ = objects[platform]
        entries[platform] = [lief.parse(str(p)) for p in paths]
    assert len(entries["linux64"]) == 2 * len(entries["aarch64-linux"])  # x86_64 also has x86-64-v3

    def functions(obj) -> set[str]:
        macho = isinstance(obj, lief.MachO.Binary)
        if macho:
            names = {s.name for s in obj.symbols if s.type == lief.MachO.Symbol.TYPE.SECTION}
        else:
            names = {s.name for s in obj.symbols if s.type == lief.ELF.Symbol.TYPE.FUNC and s.shndx != 0}
        return {n[1:] if macho and n.startswith("_") else n for n in names}

    def constants(obj) -> dict[str, bytes]:
        """The literal pools (the floating-point constants the code loads), by ELF section name."""
        names = {"__literal8": ".rodata.cst8", "__literal16": ".rodata.cst16"}
        return {names.get(s.name, s.name): bytes(s.content) for s in obj.sections
                if s.name in names or s.name in names.values()}

    base = entries["linux64"][:len(entries["aarch64-linux"])]  # the baseline level's objects
    for platform in ("darwin64", "aarch64-linux", "aarch64-darwin"):
        for linux_obj, other in zip(base, entries[platform]):
            mine, theirs = functions(linux_obj), functions(other)
            assert mine and {n for n in mine if n.startswith("engine_")} <= theirs, (platform, sorted(mine ^ theirs))
    for linux_name, mac_name in (("linux64", "darwin64"), ("aarch64-linux", "aarch64-darwin")):
        for a, b in zip(entries[linux_name], entries[mac_name]):
            pools = constants(a)
            assert ".rodata.cst8" in pools and constants(b) == pools, (linux_name, mac_name)


def test_build_for_chosen_platforms_writes_those_alone(tmp_path):
    from lumbar_fmu import build_seat

    fmu = build_seat("rigid", tmp_path, platforms=("aarch64-linux", "darwin64"))
    folders = {n.split("/")[1] for n in zipfile.ZipFile(fmu).namelist() if n.startswith("binaries/")}
    assert folders == {"aarch64-linux", "darwin64"}
    assert validate_fmu(str(fmu)) == []


def test_build_refuses_an_unknown_platform_with_the_accepted_ones(tmp_path, cli_env):
    import subprocess
    import sys

    p = subprocess.run([sys.executable, "-m", "lumbar_fmu.cli", "build", "--out", str(tmp_path), "--platforms",
                        "linux64,macos"], capture_output=True, text=True, env=cli_env, timeout=300)
    assert p.returncode == 2 and "macos" in p.stderr and ", ".join(PLATFORMS) in p.stderr, p.stderr
    assert not list(tmp_path.iterdir())  # refused before anything was written
