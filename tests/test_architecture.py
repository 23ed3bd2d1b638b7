"""The package layout of docs/architecture.md: no import circles, imports flow one way.

Every import is counted — module level, function level and under ``TYPE_CHECKING`` — and
importing ``a.b.c`` counts as importing the packages ``a.b`` and ``a`` too (Python runs their
``__init__``), which is stricter than a module-to-module graph.
"""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "src" / "unsprung"

#: Layer of each top-level name under ``unsprung`` (docs/architecture.md); a module may import
#: only from its own package or from a lower layer.
LAYERS = {
    "errors": 0,
    "fileio": 1,
    "resources": 1,
    "tables": 1,
    "data": 1,
    "linear": 2,
    "road": 2,
    "metrics": 2,
    "control": 3,
    "car": 4,
    "quarter": 4,
    "record": 5,
    "study": 6,
    "commands": 7,
    "cli": 7,
    "__main__": 8,
}
#: What may stay directly under src/unsprung/ (the CLI entry, errors, file I/O, resources, tables).
TOP_MODULES = {"__init__", "__main__", "cli", "errors", "fileio", "resources", "tables"}


def _modules() -> dict[str, Path]:
    out = {}
    for path in ROOT.rglob("*.py"):
        parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _resolve(name: str) -> str | None:
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _with_parents(name: str, importer: str) -> set[str]:
    """``unsprung.a.b`` → {``unsprung.a.b``, ``unsprung.a``}: the packages whose ``__init__``
    the import runs, less ``unsprung`` and the importer's own packages (already running)."""
    parts = name.split(".")
    own = importer.split(".")
    chain = {".".join(parts[:k]) for k in range(2, len(parts) + 1)}
    return (chain - {".".join(own[:k]) for k in range(1, len(own))}) & MODULES.keys()


def _imports(module: str) -> set[str]:
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                stem = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*stem, *([node.module] if node.module else [])])
            targets = [
                f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names
            ]
        else:
            continue
        for target in targets:
            if target.split(".")[0] == "unsprung" and (resolved := _resolve(target)):
                found |= _with_parents(resolved, module)
    found.discard(module)
    return found


GRAPH = {m: _imports(m) for m in MODULES}


def _reachable(start: str) -> set[str]:
    seen, todo = set(), list(GRAPH[start])
    while todo:
        m = todo.pop()
        if m not in seen:
            seen.add(m)
            todo.extend(GRAPH[m])
    return seen


def _top(module: str) -> str:
    return module.split(".")[1]


def test_graph_sees_known_imports():
    # the walker must see a plain import, a function-level import and an implied parent
    assert "unsprung.car.plant" in GRAPH["unsprung.car.simulate"]
    assert "unsprung.study.report.summary" in GRAPH["unsprung.study.compare"]  # inside a function
    assert "unsprung.control" in GRAPH["unsprung.car.simulate"]  # the package's __init__ runs


@pytest.mark.parametrize("module", sorted(m for m in MODULES if m != "unsprung"))
def test_no_import_circle(module):
    assert module not in _reachable(module), f"{module} imports itself back through others"


def test_imports_flow_down_the_layers():
    upward = []
    for module, targets in GRAPH.items():
        if module == "unsprung":
            continue
        for target in targets:
            mine, theirs = _top(module), _top(target)
            if mine != theirs and LAYERS[theirs] >= LAYERS[mine]:
                upward.append(f"{module} -> {target}")
    assert not upward, "imports against the layers of docs/architecture.md:\n" + "\n".join(upward)


#: Layers inside ``unsprung.study`` (docs/architecture.md): base modules, then the report and
#: the sweep engine, then the studies built on them, then what runs a study (the scenario
#: scripts' body, the benchmark that times the comparison).
STUDY_LAYERS = {
    "thesis": 0,
    "columns": 0,
    "ensemble": 0,
    "calibration": 0,
    "joint_fit": 0,
    "provenance": 0,
    "progress": 0,
    "report": 1,
    "sweep": 1,
    "compare": 2,
    "scenario": 3,
    "quarter": 2,
    "bench": 3,
}


def _study_part(module: str) -> str | None:
    parts = module.split(".")
    return parts[2] if len(parts) > 2 and parts[1] == "study" else None


def test_study_imports_flow_down_its_layers():
    upward = []
    for module, targets in GRAPH.items():
        mine = _study_part(module)
        for target in targets:
            theirs = _study_part(target)
            if mine and theirs and mine != theirs and STUDY_LAYERS[theirs] >= STUDY_LAYERS[mine]:
                upward.append(f"{module} -> {target}")
    assert not upward, "imports against the layers of unsprung.study:\n" + "\n".join(upward)


def test_every_study_part_has_a_layer():
    assert {_study_part(m) for m in MODULES} - {None} == STUDY_LAYERS.keys()


def test_every_package_has_a_layer():
    assert {_top(m) for m in MODULES if m != "unsprung"} <= LAYERS.keys()


def test_top_level_holds_only_base_modules():
    top = {p.stem for p in ROOT.glob("*.py")}
    assert top <= TOP_MODULES, f"concept modules at the top of the package: {top - TOP_MODULES}"
    assert len(top) <= 8
    assert not [name for name in top if name.startswith(("qc_", "full_car_"))]


def _packages() -> list[Path]:
    return sorted(p.parent for p in ROOT.rglob("__init__.py") if p.parent != ROOT)


@pytest.mark.parametrize("package", _packages(), ids=lambda p: p.relative_to(ROOT).as_posix())
def test_package_docstring_lists_every_module(package):
    """A reader opening a package learns what each of its modules is for."""
    name = "unsprung." + ".".join(package.relative_to(ROOT).parts)
    doc = ast.get_docstring(ast.parse((package / "__init__.py").read_text(encoding="utf-8")))
    if package.name == "data":  # data files only
        return
    parts = [p.stem for p in package.glob("*.py") if p.stem != "__init__"]
    parts += [p.name for p in package.iterdir() if (p / "__init__.py").is_file()]
    missing = [m for m in parts if f"{name}.{m}" not in (doc or "")]
    assert not missing, f"{name}'s docstring does not list {missing}"


#: What the command line may not import before it has work to do: each costs 0.2–1 s, and
#: ``--version``, ``--help`` and a misspelt name are answered before any of them is needed.
HEAVY_MODULES = ("scipy", "mujoco", "matplotlib", "dask", "rerun", "trimesh", "pycrg", "numba")

_IMPORTS_PROBE = """
import sys
from unsprung import cli
for argv in ({argvs}):
    try:
        cli.main(argv)
    except SystemExit:
        pass
print(sorted({{m.split(".")[0] for m in sys.modules}} & set({heavy!r})))
"""


@pytest.mark.parametrize(
    "argvs",
    [
        "['--version'], ['--help']",
        "['run', '--road', 'nope', '--speed', '10'], ['run', '--road', 'flat', '--speed', '10',"
        " '--controller', 'unz']",
        "['roads', 'export', '--help'], ['qc', 'frf', '--help'], ['metrics', '--help'],"
        " ['compare', '--help'], ['replay', '--help'], ['sweep', '--help'], ['bench', '--help']",
    ],
)
def test_cli_answers_without_the_heavy_imports(argvs):
    import subprocess
    import sys

    code = _IMPORTS_PROBE.format(argvs=argvs, heavy=HEAVY_MODULES)
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert out.strip().splitlines()[-1] == "[]", out[-500:]
