"""Every import and every ``subdiv.x.y`` name the docs use works as a user types it.

README.md and docs/*.md are read; from their code (fenced blocks and inline code) the test
collects each ``import``/``from ... import`` statement and each dotted name that starts with
``subdiv.``. Each runs in a fresh interpreter, since this test process has long imported
everything:

* a statement runs as written;
* a dotted name resolves attribute by attribute after a plain ``import subdiv`` (so
  ``subdiv.io.read_points`` must work without ``import subdiv.io``); then, for the longest
  part of it that is a module, ``import subdiv.a.b`` and ``from subdiv.a.b import c`` work too.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

import subdiv

REPO = Path(__file__).resolve().parents[1]
DOCS = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
PYTHONPATH = str(Path(subdiv.__file__).resolve().parents[1])

FENCE = re.compile(r"^```[^\n]*\n(.*?)^```", re.S | re.M)
INLINE = re.compile(r"`([^`\n]+)`")
_MODULE = r"[A-Za-z_][\w.]*"
_ALIAS = r"(?:\s+as\s+\w+)?"
STATEMENT = re.compile(
    rf"(?:^|(?<=[;\"'\s]))((?:from\s+{_MODULE}\s+import\s+(?:\([^)]*\)|[\w, ]+{_ALIAS}))"
    rf"|(?:import\s+{_MODULE}{_ALIAS}(?:\s*,\s*{_MODULE}{_ALIAS})*))", re.M)
DOTTED = re.compile(r"(?<![\w.\-/])subdiv(?:\.[A-Za-z_]\w*)+")


def _code_pieces(text: str) -> list[str]:
    """The fenced blocks, then the inline code of the prose around them."""
    blocks = FENCE.findall(text)
    prose = FENCE.sub("", text)
    return [*blocks, *INLINE.findall(prose)]


def _strip_prompt(line: str) -> str:
    return re.sub(r"^\s*(>>>|\.\.\.)\s?", "", line)


def collect(paths: list[Path] = DOCS) -> tuple[dict[str, str], dict[str, str]]:
    """``(statements, dotted names)``, each mapped to the first file that uses it."""
    statements: dict[str, str] = {}
    names: dict[str, str] = {}
    for path in paths:
        where = str(path.relative_to(REPO)) if path.is_relative_to(REPO) else path.name
        for piece in _code_pieces(path.read_text(encoding="utf-8")):
            code = "\n".join(_strip_prompt(line) for line in piece.splitlines())
            for match in STATEMENT.finditer(code):
                statement = " ".join(match.group(1).split()).rstrip(",")
                statements.setdefault(statement, where)
            for match in DOTTED.finditer(code):
                names.setdefault(match.group(0), where)
    return statements, names


STATEMENTS, NAMES = collect()

RESOLVE = r"""
import types
parts = NAME.split(".")
obj, modules = subdiv, ["subdiv"]
for i, part in enumerate(parts[1:], start=2):
    obj = getattr(obj, part)      # AttributeError: the documented name does not resolve
    if isinstance(obj, types.ModuleType):
        modules.append(".".join(parts[:i]))
module = modules[-1]
rest = parts[len(module.split(".")):]
exec(f"import {module}")
if rest:
    exec(f"from {module} import {rest[0]}")
"""
"""Run with NAME bound, after a plain ``import subdiv``."""

FORKER = r"""
import json, os, sys, traceback
# the third-party libraries are loaded once, before the forks; of subdiv only the package
import numpy, scipy, sympy, matplotlib
matplotlib.use("Agg")
import subdiv
jobs = json.loads(sys.stdin.read())
results = []
for kind, text in jobs:
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # a fresh subdiv in every child: nothing below the package is imported
        os.close(read)
        try:
            if kind == "name":
                exec(RESOLVE, {"subdiv": subdiv, "NAME": text})
            else:
                exec(text, {})
        except BaseException as err:
            os.write(write, f"{type(err).__name__}: {err}".encode()[:2000])
            os._exit(1)
        os._exit(0)
    os.close(write)
    with os.fdopen(read, "rb") as pipe:
        message = pipe.read().decode()
    _, status = os.waitpid(pid, 0)
    results.append(None if status == 0 else message or f"exit status {status}")
print(json.dumps(results))
"""


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, timeout=300,
                          env={"PYTHONPATH": PYTHONPATH, "PATH": "/usr/bin:/bin",
                               "MPLBACKEND": "Agg"}, cwd=REPO)


def _failures(jobs: dict[str, tuple[str, str]]) -> list[str]:
    """Run each ``(kind, text)`` job (``"name"``: a dotted name, ``"code"``: a statement)
    in its own forked child of one fresh interpreter; the failures, one line each."""
    script = f"RESOLVE = {RESOLVE!r}\n{FORKER}"
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=300, input=json.dumps(list(jobs.values())), cwd=REPO,
                          env={"PYTHONPATH": PYTHONPATH, "PATH": "/usr/bin:/bin",
                               "MPLBACKEND": "Agg"})
    assert done.returncode == 0, done.stderr
    results = json.loads(done.stdout)
    return [f"{key}: {error}" for key, error in zip(jobs, results, strict=True)
            if error is not None]


def test_the_collector_finds_what_the_docs_use() -> None:
    # the check must be able to fail: these are written in the docs today
    assert "subdiv.shape.check" in NAMES and "subdiv.fractal.fractal_report" in NAMES
    assert "subdiv.io.read_points" in NAMES and "subdiv.analysis.jsr" in NAMES
    assert "from subdiv.fit import interpolate" in STATEMENTS and "import subdiv" in STATEMENTS
    assert collect([REPO / "docs" / "guide.md"])[1]["subdiv.shape.check"] == "docs/guide.md"


def test_a_name_that_does_not_exist_fails(tmp_path: Path) -> None:
    page = tmp_path / "page.md"
    page.write_text("Call `subdiv.nowhere.thing` or\n```\n>>> from subdiv.nowhere import x\n```\n")
    statements, names = collect([page])
    assert set(names) == {"subdiv.nowhere", "subdiv.nowhere.thing"}
    assert list(statements) == ["from subdiv.nowhere import x"]
    assert _failures({n: ("name", n) for n in names}) != []
    assert _failures({s: ("code", s) for s in statements}) != []


def test_every_documented_import_statement_runs() -> None:
    bad = _failures({f"{s}  ({where})": ("code", s) for s, where in STATEMENTS.items()})
    assert not bad, "\n".join(bad)


def test_every_documented_dotted_name_resolves_and_imports() -> None:
    bad = _failures({f"{n}  ({where})": ("name", n) for n, where in NAMES.items()})
    assert not bad, "\n".join(bad)


PROBE_DIR = """
import json, sys
import subdiv
names = dir(subdiv)
heavy = [m for m in ("sympy", "numpy", "scipy", "matplotlib") if m in sys.modules]
missing = [n for n in names if not hasattr(subdiv, n)]
print(json.dumps({"names": names, "heavy_before_getattr": heavy, "missing": missing}))
"""


def test_dir_lists_public_names_only_and_each_resolves() -> None:
    result = _run("-c", PROBE_DIR)
    assert result.returncode == 0, result.stderr
    info = json.loads(result.stdout)
    names = set(info["names"])
    assert not names & {"Any", "TYPE_CHECKING", "annotations", "lazy_exports"}
    assert not [n for n in names if n.startswith("_") and not n.startswith("__")]
    assert set(subdiv.__all__) <= names
    assert {"analysis", "io", "core", "refinement", "shape", "fractal"} <= names
    assert info["heavy_before_getattr"] == []  # dir() itself imports nothing heavy
    assert info["missing"] == []


@pytest.mark.parametrize("package", ["analysis", "io", "core", "data", "fit", "surface",
                                      "plotting", "refinement", "cli", "web"])
def test_every_package_lists_public_names_and_reaches_its_submodules(package: str) -> None:
    probe = (f"import importlib, pkgutil, subdiv\np = subdiv.{package}\n"
             "subs = [i.name for i in pkgutil.iter_modules(p.__path__) "
             "if not i.name.startswith('_')]\n"
             "print(sorted(set(subs) - set(dir(p))), "
             "[s for s in subs if getattr(p, s) is None], "
             "sorted({'Any', 'TYPE_CHECKING', 'annotations', 'lazy_exports'} & set(dir(p))))")
    result = _run("-c", probe)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[] [] []"


def test_import_subdiv_stays_light() -> None:
    probe = ("import sys, subdiv\nsubdiv.analysis\nsubdiv.io\n"
             "print(sorted(m for m in ('sympy', 'numpy', 'scipy') if m in sys.modules))")
    result = _run("-c", probe)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"


# the one table of lazy exports (subdiv.core.lazy.EXPORTS) ------------------------------

def _type_checking_names(package: str) -> set[str]:
    """The names a package's ``if TYPE_CHECKING:`` block imports (what static checkers see)."""
    import ast
    import importlib.util

    origin = importlib.util.find_spec(package).origin
    tree = ast.parse(Path(origin).read_text(encoding="utf-8"))
    found: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.If) and getattr(node.test, "id", None) == "TYPE_CHECKING":
            for statement in ast.walk(node):
                if isinstance(statement, ast.ImportFrom | ast.Import):
                    found |= {a.asname or a.name.split(".")[0] for a in statement.names}
    return found


@pytest.mark.parametrize("package", sorted(__import__("subdiv.core.lazy").core.lazy.EXPORTS))
def test_the_export_table_drives_all_dir_and_the_static_imports(package: str) -> None:
    import importlib

    from subdiv.core.lazy import EXPORTS, public_names

    module = importlib.import_module(package)
    table = EXPORTS[package]
    assert set(public_names(package)) == set(table)
    assert set(table) <= set(module.__all__) and set(table) <= set(dir(module))
    assert set(module.__all__) - set(table) <= {"__version__"}  # nothing listed elsewhere
    for name, (home, attribute) in table.items():  # each entry is the object it names
        target = importlib.import_module(home)
        assert getattr(module, name) is (target if attribute is None
                                         else getattr(target, attribute)), name
    assert _type_checking_names(package) == set(table)  # type checkers see the same names
