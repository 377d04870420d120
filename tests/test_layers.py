"""The package's folders are its layers, and imports point down only.

Every ``import`` in every module (including imports inside functions) is read from the
source; a module may import its own package or a package of a lower rank. A new top-level
package must be given a rank here, so the rule cannot be bypassed by forgetting it.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import subdiv

ROOT = Path(subdiv.__file__).parent

# rank of each top-level part of the package; equal ranks may not import each other
RANKS: dict[str, int] = {
    "core": 0,
    "_kernel": -1,  # the compiled extension: below everything, imports nothing of ours
    "data": 1,
    "checker": 1,  # the certificate checker: core only, never the analysis it checks
    "refinement": 2,
    "analysis": 3,
    "fit": 4,
    "surface": 4,
    "design": 4,  # scheme design: asks the analysis for estimates and certificates
    "io": 5,
    "plotting": 6,
    "cli": 7,
    "web": 7,
}
TOP = 99  # subdiv/__init__.py, __main__.py and the short paths sit above everything
# short paths the docs use (`import subdiv.shape`): each file only hands over the module
# it names, so it may sit beside the layers
SHORT_PATHS = {"shape": "subdiv.analysis.shape", "fractal": "subdiv.analysis.fractal"}

# the upward imports the layering allows, each by name: (module, layer it imports) -> why.
# Scheme.analyze and Scheme.plot are notebook conveniences on the core's Scheme that forward
# to the analysis and plotting layers; each imports its target inside the method (so the
# core imports and tests without them) and is the whole of its method.
UPWARD_EXCEPTIONS: dict[tuple[str, str], str] = {
    ("core/scheme.py", "analysis"): "Scheme.analyze forwards to subdiv.analysis.report.analyze",
    ("core/scheme.py", "plotting"): "Scheme.plot forwards to subdiv.plotting.plot_curve",
}


def _part(module_path: Path) -> str:
    rel = module_path.relative_to(ROOT)
    return rel.parts[0].removesuffix(".py") if len(rel.parts) > 1 else rel.stem


def _rank(part: str) -> int:
    if part in ("__init__", "__main__", *SHORT_PATHS):
        return TOP
    if part not in RANKS:
        raise AssertionError(f"subdiv/{part} has no layer rank in tests/test_layers.py")
    return RANKS[part]


def _imported_parts(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = ["subdiv", *path.relative_to(ROOT).parent.parts]
    found: set[str] = set()
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                full = ".".join(base + ([node.module] if node.module else []))
                names = [full] if node.module else [f"{full}.{a.name}" for a in node.names]
            elif node.module:
                names = [node.module]
                if node.module == "subdiv":
                    names = [f"subdiv.{a.name}" for a in node.names]
        if (isinstance(node, ast.Call) and node.args
                and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)
                and (getattr(node.func, "attr", None) == "import_module"
                     or getattr(node.func, "id", None) == "import_module")):
            names = [node.args[0].value]  # a module looked up by name is an import too
        for name in names:
            parts = name.split(".")
            if parts[0] == "subdiv" and len(parts) > 1:
                found.add(parts[1])
            elif parts == ["subdiv"]:
                found.add("__init__")
    return found


MODULES = sorted(p for p in ROOT.rglob("*.py") if "__pycache__" not in p.parts)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_imports_point_down(path: Path) -> None:
    own = _part(path)
    rank = _rank(own)
    for target in _imported_parts(path):
        if target == own or (str(path.relative_to(ROOT)), target) in UPWARD_EXCEPTIONS:
            continue
        assert _rank(target) < rank, (
            f"{path.relative_to(ROOT)} ({own}, rank {rank}) imports subdiv.{target} "
            f"(rank {_rank(target)}): imports must point down")


def test_the_certificate_checker_imports_nothing_but_core() -> None:
    # independence: a bug in subdiv.analysis must not be able to hide in the check
    for path in sorted((ROOT / "checker").rglob("*.py")):
        assert _imported_parts(path) <= {"checker", "core"}, path


def test_no_module_sits_flat_beside_the_layers() -> None:
    flat = sorted(p.name for p in ROOT.glob("*.py"))
    assert flat == sorted(["__init__.py", "__main__.py", *(f"{n}.py" for n in SHORT_PATHS)]), flat


@pytest.mark.parametrize("short", sorted(SHORT_PATHS))
def test_a_short_path_is_the_module_it_names(short: str) -> None:
    # nothing but the hand-over: the module it names, placed in sys.modules under its name
    import importlib

    path = ROOT / f"{short}.py"
    assert _imported_parts(path) == {"analysis"}
    assert "sys.modules[__name__] = " in path.read_text(encoding="utf-8")
    assert importlib.import_module(f"subdiv.{short}") is importlib.import_module(
        SHORT_PATHS[short])


def test_the_checker_sees_an_upward_import(tmp_path: Path) -> None:
    # the walker must find lazy imports inside functions, relative and absolute
    probe = ROOT / "refinement" / "_probe_for_test.py"
    assert not probe.exists()
    try:
        probe.write_text("def f():\n    from ..analysis import limit\n    import subdiv.cli\n")
        assert _imported_parts(probe) == {"analysis", "cli"}
    finally:
        probe.unlink()


def _module_level_imports(path: Path) -> set[str]:
    """Layers imported by statements outside any function (run when the module loads)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.Import | ast.ImportFrom):
            for name in ([a.name for a in node.names] if isinstance(node, ast.Import)
                         else [node.module or ""]):
                parts = name.split(".")
                if parts[0] == "subdiv" and len(parts) > 1:
                    found.add(parts[1])
    return found


@pytest.mark.parametrize("edge", sorted(UPWARD_EXCEPTIONS), ids=lambda e: f"{e[0]}->{e[1]}")
def test_each_named_upward_import_exists_and_is_only_inside_a_function(
        edge: tuple[str, str]) -> None:
    # a stale exception would hide the next real upward import; a module-level one would
    # make the lower layer load the upper one
    module, target = edge
    path = ROOT / module
    assert target in _imported_parts(path), f"{module} no longer imports {target}: drop it"
    assert target not in _module_level_imports(path), f"{module} imports {target} at load"


def test_a_module_looked_up_by_name_counts_as_an_import() -> None:
    probe = ROOT / "core" / "_probe_for_test.py"
    assert not probe.exists()
    try:
        probe.write_text("import importlib\n"
                         "def f():\n    return importlib.import_module('subdiv.plotting')\n")
        assert _imported_parts(probe) == {"plotting"}
    finally:
        probe.unlink()
