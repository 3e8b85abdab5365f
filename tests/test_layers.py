"""The package's layer contract: every import points down the data flow, and none is cyclic.

problem -> model -> collision -> ompl_bridge -> planners -> trajectory -> task -> outputs
-> bench -> studies -> cli -> api (the Python API, which uses the commands' checks).  A
module may import its own subpackage and the subpackages before it; ``asdtrrt_ompl.errors``,
``asdtrrt_ompl.files``, ``asdtrrt_ompl.names`` (the vocabulary) and the package root (for
the version) are the base every layer may use.  Imports inside functions count: a lazy import is
still a dependency.

The paper's studies use the benchmark machinery through its public surface only (the names
``asdtrrt_ompl.bench`` exports), and the machinery never reaches up into the studies.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "asdtrrt_ompl"
LAYERS = ("problem", "model", "collision", "ompl_bridge", "planners", "trajectory", "task",
          "outputs", "bench", "studies", "cli", "api")
BASE = {"asdtrrt_ompl", "asdtrrt_ompl.errors", "asdtrrt_ompl.files", "asdtrrt_ompl.names"}


def _module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path) -> set[str]:
    """Every ``asdtrrt_ompl...`` module imported anywhere in the file (absolute or relative)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    here = _module_name(path).split(".")
    package = here if path.name == "__init__.py" else here[:-1]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("asdtrrt_ompl")}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                name = ".".join(base + ([node.module] if node.module else []))
            else:
                name = node.module or ""
            if name.startswith("asdtrrt_ompl"):
                out.add(name)
                # "from asdtrrt_ompl.x import y" may import the module asdtrrt_ompl.x.y
                for alias in node.names:
                    sub = PACKAGE.parent / f"{name}.{alias.name}".replace(".", "/")
                    if sub.exists() or sub.with_suffix(".py").exists():
                        out.add(f"{name}.{alias.name}")
    return out


def _layer(module: str) -> int | None:
    parts = module.split(".")
    if module in BASE or len(parts) < 2:
        return None
    return LAYERS.index(parts[1]) if parts[1] in LAYERS else None


def _graph() -> dict[str, set[str]]:
    return {_module_name(p): _imports(p) for p in PACKAGE.rglob("*.py")}


@pytest.mark.slow
def test_every_module_is_in_a_layer_or_the_base():
    for module in _graph():
        assert module in BASE or module == "asdtrrt_ompl.__main__" or _layer(module) is not None, \
            f"{module} is in no layer: put it in one of {LAYERS}"


def test_no_upward_import():
    bad = []
    for module, imports in _graph().items():
        mine = _layer(module)
        if mine is None:
            continue
        for target in imports:
            theirs = _layer(target)
            if theirs is not None and theirs > mine:
                bad.append(f"{module} imports {target} ({LAYERS[theirs]} is above {LAYERS[mine]})")
    assert not bad, "\n".join(sorted(bad))


@pytest.mark.slow
def test_no_import_cycle():
    graph = _graph()
    modules = set(graph)
    edges = {m: {t for t in graph[m] if t in modules and t != m} for m in graph}
    # A package's __init__ importing its own modules is how packages re-export: not a cycle
    # of the design, so edges from a package to its own children are left out.
    for m in edges:
        edges[m] = {t for t in edges[m] if not t.startswith(m + ".")}
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> None:
        state[m] = 1
        stack.append(m)
        for t in sorted(edges[m]):
            if state.get(t) == 1:
                cycle = stack[stack.index(t):] + [t]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if t not in state:
                visit(t)
        stack.pop()
        state[m] = 2

    for m in sorted(edges):
        if m not in state:
            visit(m)


def _in(module: str, package: str) -> bool:
    return module == package or module.startswith(package + ".")


@pytest.mark.slow
def test_bench_never_imports_the_studies():
    bad = [f"{m} imports {t}" for m, imports in _graph().items() if _in(m, "asdtrrt_ompl.bench")
           for t in imports if _in(t, "asdtrrt_ompl.studies")]
    assert not bad, "\n".join(sorted(bad))


def test_studies_use_only_the_public_surface_of_bench():
    import asdtrrt_ompl.bench as bench

    bad = []
    for path in (PACKAGE / "studies").rglob("*.py"):
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module == "asdtrrt_ompl.bench":
                bad += [f"{path.name}: {a.name} is not exported by asdtrrt_ompl.bench"
                        for a in node.names if a.name not in bench.__all__]
        bad += [f"{path.name} imports {t}" for t in _imports(path)
                if _in(t, "asdtrrt_ompl.bench") and t != "asdtrrt_ompl.bench"]
    assert not bad, "\n".join(sorted(bad))


def test_every_public_name_of_bench_resolves():
    import asdtrrt_ompl.bench as bench

    for name in bench.__all__:
        value = getattr(bench, name)
        # bench's own functions and classes (nothing of another layer passed on), or a
        # constant of it (a file or manifest key name).
        assert isinstance(value, str) or value.__module__.startswith("asdtrrt_ompl.bench."), \
            name


def test_the_contract_catches_a_violation(tmp_path, monkeypatch):
    """The checker itself works: an upward import in a fake package is reported."""
    fake = tmp_path / "asdtrrt_ompl"
    (fake / "model").mkdir(parents=True)
    (fake / "bench").mkdir()
    for d in (fake, fake / "model", fake / "bench"):
        (d / "__init__.py").write_text("")
    (fake / "bench" / "runner.py").write_text("")
    (fake / "model" / "robot.py").write_text("from asdtrrt_ompl.bench.runner import x\n")
    monkeypatch.setattr(__import__(__name__), "PACKAGE", fake)
    with pytest.raises(AssertionError, match="model.robot imports asdtrrt_ompl.bench.runner"):
        test_no_upward_import()


def test_the_bench_and_studies_rules_catch_violations(tmp_path, monkeypatch):
    """bench/ reaching up into studies/, and a study importing a bench module, are reported."""
    fake = tmp_path / "asdtrrt_ompl"
    for d in (fake, fake / "bench", fake / "studies"):
        d.mkdir(parents=True, exist_ok=True)
        (d / "__init__.py").write_text("")
    (fake / "bench" / "campaign.py").write_text("from asdtrrt_ompl.studies import tables\n")
    (fake / "studies" / "tables.py").write_text("")
    (fake / "studies" / "run.py").write_text("from asdtrrt_ompl.bench.campaign import x\n")
    monkeypatch.setattr(__import__(__name__), "PACKAGE", fake)
    with pytest.raises(AssertionError, match="bench.campaign imports asdtrrt_ompl.studies"):
        test_bench_never_imports_the_studies()
    with pytest.raises(AssertionError, match="run.py imports asdtrrt_ompl.bench.campaign"):
        test_studies_use_only_the_public_surface_of_bench()
