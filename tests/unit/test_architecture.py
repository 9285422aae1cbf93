"""The package's architecture, read from its source: one-way imports between the layers (lazy
imports included), no import cycles, ``seats`` independent of ``lumbar_fmu``, nothing importing the
CLI, at most 8 modules at the package's top and none over 450 lines."""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
#: the layers, bottom up: a module may import its own layer and the ones below
LAYERS = {"parameters": 0, "errors": 0, "version": 0, "checks": 0, "kernels": 1, "model": 2,
          "solve": 3, "analysis": 4, "experiments": 5, "studies": 6, "fmi": 7, "cli": 8,
          "__main__": 9}


def _module_name(path: Path) -> str:
    rel = path.relative_to(REPO).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _imports(path: Path) -> set[str]:
    """Every module ``path`` imports, at any depth of its code (lazy imports too), resolved to
    the ``lumbar_fmu`` and ``seats`` module (or package) names."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            for a in node.names:  # "from .. import checks" imports the module checks
                sub = f"{mod}.{a.name}"
                out.add(sub if _is_module(sub) else mod)
    return {m for m in out if m.split(".")[0] in ("lumbar_fmu", "seats")}


def _is_module(name: str) -> bool:
    path = REPO.joinpath(*name.split("."))
    return path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()


def _modules(root: str) -> dict[str, Path]:
    return {_module_name(p): p for p in (REPO / root).rglob("*.py")}


MODULES = {**_modules("lumbar_fmu"), **_modules("seats")}


def _graph() -> dict[str, set[str]]:
    g = {}
    for name, path in MODULES.items():
        # edges to existing modules only (``from x import name`` adds x.name, kept only if a module)
        g[name] = {m for m in _imports(path) if m in MODULES and m != name}
    return g


def _layer(module: str) -> int | None:
    parts = module.split(".")
    if parts[0] != "lumbar_fmu" or len(parts) == 1:
        return None
    return LAYERS[parts[1]]


def test_imports_flow_one_way():
    bad = []
    for mod, deps in _graph().items():
        lm = _layer(mod)
        if lm is None:
            continue
        for d in deps:
            ld = _layer(d)
            if ld is not None and ld > lm:
                bad.append(f"{mod} (layer {lm}) imports {d} (layer {ld})")
            if d == "lumbar_fmu":
                bad.append(f"{mod} imports the package's public API")
    assert not bad, "\n".join(bad)


def test_no_import_cycles():
    g = {m: {d for d in deps if d != "lumbar_fmu"} for m, deps in _graph().items() if m != "lumbar_fmu"}
    state: dict[str, int] = {}
    cycles = []

    def visit(m, stack):
        state[m] = 1
        for d in sorted(g.get(m, ())):
            if state.get(d) == 1:
                cycles.append(" -> ".join(stack[stack.index(d):] + [d]))
            elif d not in state:
                visit(d, stack + [d])
        state[m] = 2

    for m in sorted(g):
        if m not in state:
            visit(m, [m])
    assert not cycles, "\n".join(cycles)


def test_seats_import_nothing_of_lumbar_fmu():
    bad = {m: sorted(d for d in _imports(p) if d.startswith("lumbar_fmu"))
           for m, p in MODULES.items() if m.startswith("seats")}
    assert not any(bad.values()), bad


def test_nothing_imports_the_cli():
    users = [m for m, deps in _graph().items() if "lumbar_fmu.cli" in deps and m != "lumbar_fmu.__main__"]
    assert not users


def test_package_top_and_module_sizes():
    top = [p for p in (REPO / "lumbar_fmu").glob("*.py")]
    assert len(top) <= 8, [p.name for p in top]
    long = {m: n for m, p in MODULES.items() if (n := len(p.read_text().splitlines())) > 450}
    assert not long, long


@pytest.mark.parametrize("layer", sorted(k for k in LAYERS if (REPO / "lumbar_fmu" / k).is_dir()))
def test_every_subpackage_says_what_it_is(layer):
    init = REPO / "lumbar_fmu" / layer / "__init__.py"
    assert ast.get_docstring(ast.parse(init.read_text()))
