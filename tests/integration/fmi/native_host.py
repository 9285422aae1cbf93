"""The tests' plain C FMI host (``native/host.c``): compiled with ``python -m ziglang cc`` for
Linux (x86_64 and aarch64) and Windows and for FMI 2.0 or 3.0, run on an FMU's binary in a process
with an empty environment (``env -i``), the Windows one under wine, the aarch64 one under Debian's
qemu-user with Debian's aarch64 glibc (``libc6-arm64-cross``)."""
from __future__ import annotations

import shutil
import subprocess
import sys
import uuid
import zipfile
from dataclasses import dataclass
from pathlib import Path

HOST_C = Path(__file__).parent / "native" / "host.c"
TARGETS = {"linux64": ("x86_64-linux-gnu.2.17", "host", ".so"),
           "win64": ("x86_64-windows-gnu", "host.exe", ".dll"),
           "aarch64-linux": ("aarch64-linux-gnu.2.17", "host-aarch64", ".so")}
#: the binaries folder of each platform per FMI version
FOLDERS = {"2.0": {"linux64": "linux64", "win64": "win64", "aarch64-linux": "aarch64-linux"},
           "3.0": {"linux64": "x86_64-linux", "win64": "x86_64-windows", "aarch64-linux": "aarch64-linux"}}
#: Debian's aarch64 glibc (libc6-arm64-cross): the loader and libraries qemu runs the host with
AARCH64_SYSROOT = Path("/usr/aarch64-linux-gnu")


def fmi_headers() -> Path:
    import fmpy

    return Path(fmpy.__file__).parent / "c-code"


def compile_host(platform: str, out_dir: Path, fmi_version: str = "2.0") -> Path:
    """The host program for ``platform`` and ``fmi_version`` in ``out_dir``."""
    target, name, _ = TARGETS[platform]
    out = Path(out_dir) / (name if fmi_version == "2.0" else name.replace("host", "host3"))
    cmd = [sys.executable, "-m", "ziglang", "cc", "-target", target, "-O2", "-std=c11", f"-I{fmi_headers()}",
           str(HOST_C), "-o", str(out)] + ([] if fmi_version == "2.0" else ["-DFMI3"])
    if platform != "win64":
        cmd += ["-ldl", "-lm", "-D_POSIX_C_SOURCE=200809L"]
    subprocess.run(cmd, check=True, capture_output=True, cwd=out_dir)
    return out


def qemu_aarch64() -> str | None:
    """qemu's aarch64 user-mode emulator, if it and an aarch64 glibc to run under it are installed."""
    qemu = shutil.which("qemu-aarch64") or shutil.which("qemu-aarch64-static")
    return qemu if qemu and (AARCH64_SYSROOT / "lib" / "ld-linux-aarch64.so.1").exists() else None


def wine() -> str | None:
    """The wine launcher, if installed."""
    return shutil.which("wine") or shutil.which("wine64")


@dataclass
class Unzipped:
    root: Path
    model: str
    guid: str
    vr: dict[str, int]
    fmi_version: str = "2.0"

    def library(self, platform: str) -> Path:
        return self.root / "binaries" / FOLDERS[self.fmi_version][platform] / (self.model + TARGETS[platform][2])

    @property
    def resources_uri(self) -> str:
        """What instantiation takes: FMI 2.0 a file URI, FMI 3.0 a path ending in a separator."""
        res = self.root / "resources"
        return res.as_uri() if self.fmi_version == "2.0" else str(res) + "/"


def unzip(fmu: Path, dest: Path) -> Unzipped:
    from fmpy import read_model_description

    md = read_model_description(str(fmu))
    with zipfile.ZipFile(fmu) as z:
        z.extractall(dest)
    return Unzipped(Path(dest), md.coSimulation.modelIdentifier, md.guid,
                    {v.name: v.valueReference for v in md.modelVariables}, md.fmiVersion)


@dataclass
class HostRun:
    returncode: int
    lines: list[str]
    stderr: str

    def calls(self, name: str) -> list[list[str]]:
        """The result lines of the calls named ``name`` (their fields after the name)."""
        return [ln.split()[1:] for ln in self.lines if ln.split()[:1] == [name]]

    def statuses(self, name: str) -> list[int]:
        return [int(f[0]) for f in self.calls(name)]

    @property
    def log(self) -> list[str]:
        return [ln for ln in self.lines if ln.startswith("LOG ")]

    def outputs(self) -> list[tuple[float, float]]:
        return [(float(t), float(v)) for t, v in self.calls("out")]


def run_host(host: Path, library: Path, script: list[str], tmp: Path, timeout: float = 300,
             env: dict[str, str] | None = None, valgrind: bool = False) -> HostRun:
    """Play ``script`` (lines of host.c's commands) on ``library`` in a process with an empty
    environment but ``env`` (the Windows host under wine, which gets only what wine itself needs);
    ``valgrind``: the Linux host under valgrind's memcheck, with full leak checking (its report in
    ``stderr``). The host's address space is capped at 4 GiB (16 GiB under valgrind): a size field
    believed from a damaged file shows as a failed allocation, not as a swapped-out machine."""
    extra = dict(env or {})
    path = Path(tmp) / f"script-{uuid.uuid4().hex}.txt"
    path.write_text("\n".join(script) + "\n", encoding="utf-8")
    if host.suffix == ".exe":
        env = {"WINEDEBUG": "-all", "HOME": str(tmp), "WINEPREFIX": str(Path(tmp) / "wineprefix"),
               "PATH": "/usr/bin:/bin", **extra}
        cmd = [wine(), str(host), str(library), str(path)]
    elif host.name.startswith("host-aarch64") or host.name.startswith("host3-aarch64"):
        env = {}
        cmd = ["/usr/bin/env", "-i", *[f"{k}={v}" for k, v in extra.items()], qemu_aarch64(), "-L",
               str(AARCH64_SYSROOT), str(host), str(library), str(path)]
    else:
        env = {}
        memcheck = [shutil.which("valgrind") or "valgrind", "--leak-check=full", "--show-leak-kinds=definite",
                    "--errors-for-leak-kinds=definite", "--track-fds=no"] if valgrind else []
        cmd = ["/usr/bin/env", "-i", *[f"{k}={v}" for k, v in extra.items()], *memcheck, str(host), str(library),
               str(path)]
    cap = (16 if valgrind else 4) * 2**30

    def limit() -> None:
        import resource

        resource.setrlimit(resource.RLIMIT_AS, (cap, cap))

    r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=timeout, cwd=tmp,
                       preexec_fn=None if host.suffix == ".exe" else limit)
    return HostRun(r.returncode, r.stdout.splitlines(), r.stderr)
