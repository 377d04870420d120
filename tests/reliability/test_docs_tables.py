"""The finding -> test tables of docs/reliability*.md name tests that exist, and the table of
docs/reliability.md has a row for every case of issue 11.

In a table cell, `` `path.py::name` `` names a test (paths are under ``tests/reliability/``
unless they start with ``tests/``), `` `::name` `` or a bare `` `test_name` `` a test in
the file named before it in the same cell, `` `path.py` `` a file, and names after the word
"Rust" ``fn``s of ``cargo test`` in ``src/``.
"""

from __future__ import annotations

import ast
import re
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAGES = sorted((ROOT / "docs").glob("reliability*.md"))

# The cases of issue 11, class by class, in its order (the audit's extras are marked there).
CASES = {"Crash": 4, "Data loss": 6, "Wrong result": 10, "Wrong error type": 16,
         "Unbounded work": 13, "Cosmetic": 9}

TOKEN = re.compile(r"(Rust\s+)?`([^`]+)`")
PY_REF = re.compile(r"^((?:tests/|benchmarks/)?[\w/]*\.py)(?:::(\w+))?$")


def _rows(page: Path) -> list[list[str]]:
    """The body rows of every table on the page, as lists of cells."""
    rows = []
    for line in page.read_text().splitlines():
        if not line.startswith("|") or re.match(r"^\|[\s\-|:]+\|$", line):
            continue
        rows.append([cell.strip() for cell in line.strip().strip("|").split("|")])
    return rows


@cache
def _functions(path: Path) -> frozenset[str]:
    tree = ast.parse(path.read_text())
    return frozenset(node.name for node in ast.walk(tree)
                     if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef))


@cache
def _rust_tests() -> frozenset[str]:
    names = set()
    for source in (ROOT / "src").rglob("*.rs"):
        names.update(re.findall(r"\bfn\s+(\w+)\s*\(", source.read_text()))
    return frozenset(names)


def _references(cell: str) -> list[tuple[str, Path | None, str | None]]:
    """(kind, file, function) for each reference in a cell; kind is "py" or "rust"."""
    found: list[tuple[str, Path | None, str | None]] = []
    current: Path | None = None
    rust = False
    for prefix, token in TOKEN.findall(cell):
        rust = bool(prefix) or (rust and re.fullmatch(r"[a-z0-9_:]+", token) is not None
                                and not token.endswith(".py"))
        if rust:
            found.append(("rust", None, token.split("::")[-1]))
            continue
        match = PY_REF.match(token)
        if match:
            name = match.group(1)
            current = ROOT / name if name.startswith(("tests/", "benchmarks/")) else \
                ROOT / "tests" / "reliability" / name
            found.append(("py", current, match.group(2)))
        elif current is not None and re.fullmatch(r"(::)?test_\w+", token):
            found.append(("py", current, token.removeprefix("::")))
    return found


def test_pages_exist() -> None:
    assert {p.name for p in PAGES} >= {"reliability.md", "reliability-parser.md",
                                       "reliability-files.md", "reliability-kernel.md"}


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_named_test_exists(page: Path) -> None:
    missing = []
    for row in _rows(page):
        for kind, path, function in _references(row[-1]):
            if kind == "rust":
                if function not in _rust_tests():
                    missing.append(f"Rust {function}")
            elif not path.is_file():
                missing.append(str(path.relative_to(ROOT)))
            elif function is not None and function not in _functions(path):
                missing.append(f"{path.relative_to(ROOT)}::{function}")
    assert not missing, f"{page.name} names tests that do not exist: {missing}"


def test_every_case_of_the_issue_has_a_row_with_a_test() -> None:
    rows = {row[0]: row for row in _rows(ROOT / "docs" / "reliability.md")
            if re.match(r"^[A-Z][a-z ]+ \d+", row[0])}
    ids = {re.match(r"^([A-Z][a-z ]+ \d+)", key).group(1): row for key, row in rows.items()}
    expected = {f"{kind} {k}" for kind, count in CASES.items() for k in range(1, count + 1)}
    assert set(ids) == expected, (sorted(expected - set(ids)), sorted(set(ids) - expected))
    for case, row in ids.items():
        assert any(kind == "rust" or function for kind, _, function in _references(row[-1])), \
            f"{case} names no test"


def test_no_finding_is_left_open() -> None:
    for page in PAGES:
        text = page.read_text().lower()
        for phrase in ("not covered", "not done", "not yet fixed"):
            assert phrase not in text, f"{page.name} still says {phrase!r}"


def test_the_reference_parser_reads_the_forms_used() -> None:
    refs = _references("`test_kernel.py::test_a`, `::test_b`, `test_c`; Rust `m::fn_d`, "
                       "`fn_e`; `tests/test_sweep.py` (`--time-limit`)")
    assert [(k, p.name if p else None, f) for k, p, f in refs] == [
        ("py", "test_kernel.py", "test_a"), ("py", "test_kernel.py", "test_b"),
        ("py", "test_kernel.py", "test_c"), ("rust", None, "fn_d"), ("rust", None, "fn_e"),
        ("py", "test_sweep.py", None)]
