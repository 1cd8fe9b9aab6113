"""The package's layers, read from its import statements (no module is imported).

    cli, sweep, postprocess          the top: commands and what follows a run
    run/                             the time loop, checkpoints, health, backend, pre-flight
    sph/                             the WCSPH scheme in Taichi
    case/, waves/                    case files and geometry; wave theory (numpy)
    analysis/, viz/                  read the run directory only (numpy, scipy, matplotlib)
    rundir                           the run directory: the one interface between them
    workers                          a map over snapshots on processes (standard library only)

The rules are structural facts about the code, so they hold exactly: no tolerance.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "taichi_sph"
MAX_LINES = 500


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> set[str]:
    """Absolute names of everything a module imports (at any depth of its code)."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module
            found.add(mod)
            found.update(f"{mod}.{a.name}" for a in node.names)  # submodules imported by name
    return found


MODULES = {_module_name(p): p for p in PACKAGE.rglob("*.py")}
GRAPH = {m: {i for i in _imports(p) if i in MODULES and i != m} for m, p in MODULES.items()}
USES_TAICHI = {m for m, p in MODULES.items()
               if any(i == "taichi" or i.startswith("taichi.") for i in _imports(p))}


def _reach(start: str) -> set[str]:
    seen, todo = set(), [start]
    while todo:
        for nxt in GRAPH[todo.pop()] - seen:
            seen.add(nxt)
            todo.append(nxt)
    return seen


def _layer(*prefixes):
    return sorted(m for m in MODULES if any(m == p or m.startswith(p + ".") for p in prefixes))


def test_the_import_graph_was_read():
    """The parse found the layers (a guard against a test that checks nothing)."""
    assert {"taichi_sph.sph.solver", "taichi_sph.run.loop", "taichi_sph.analysis.breaking",
            "taichi_sph.viz.frames", "taichi_sph.rundir"} <= set(MODULES)
    assert "taichi_sph.sph.kernel" in USES_TAICHI and "taichi_sph.sph.solver" in USES_TAICHI
    assert "taichi_sph.sph.kernel" in GRAPH["taichi_sph.sph.solver"]


@pytest.mark.parametrize("module", _layer("taichi_sph.sph"))
def test_the_scheme_knows_nothing_above_it(module):
    """The SPH scheme never imports the run loop, analysis, pictures or the command line."""
    above = _layer("taichi_sph.run", "taichi_sph.analysis", "taichi_sph.viz", "taichi_sph.cli",
                   "taichi_sph.sweep", "taichi_sph.postprocess")
    assert not _reach(module) & set(above)


@pytest.mark.parametrize("module", _layer("taichi_sph.analysis", "taichi_sph.viz",
                                          "taichi_sph.case", "taichi_sph.waves",
                                          "taichi_sph.rundir"))
def test_analysis_and_pictures_run_without_taichi(module):
    """Analysis, pictures, cases and wave theory import no module that imports Taichi, so
    they run on a machine (or in a process) without it."""
    assert module not in USES_TAICHI
    assert not _reach(module) & USES_TAICHI


def test_no_import_cycle():
    """No module reaches itself through the imports of others."""
    cycles = sorted(m for m in MODULES if m in _reach(m))
    assert not cycles


@pytest.mark.parametrize("module", sorted(MODULES))
def test_modules_stay_readable(module):
    """Every module is under 500 lines: one concept a file."""
    assert len(MODULES[module].read_text().splitlines()) < MAX_LINES
