"""Every ```bash, ```sh and ```python block of README.md and docs/*.md runs as written.

Shell blocks run with ``bash -e`` in a temporary folder that holds only a link to the
repository's ``benchmarks/`` scripts (so they may only name data that ship with subdiv),
with the test interpreter's ``bin`` folder first on the PATH, the way a reader runs them
from the root of a clone after installing. Only the setup commands in :data:`SETUP` are left
out: installing is the test environment's job. A ``.venv/bin/`` prefix is dropped, since
that folder is the one on the PATH. The Python blocks of one document run in order in one
namespace (a reader's session), also in an empty temporary folder.

A block may be skipped only with ``<!-- snippet: skip REASON -->`` on the line before it;
the reasons are listed in :data:`ALLOWED_SKIPS` so that a new skip is a visible decision.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCUMENTS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BIN = Path(sys.executable).parent

SETUP = (
    re.compile(r"^python3? -m venv\b"),
    re.compile(r"^(\S*/)?pip3? install\b"),
    re.compile(r"^bash \.ci/run$"),
)
"""Install and set-up commands, left out of shell blocks (the test environment is set up)."""

ALLOWED_SKIPS = {
    ("README.md", "the full benchmark runs"),
    ("guide.md", "renders all ten figures"),
    ("sweeps.md", "the full benchmark run"),
    ("reliability-files.md", "fuzzing runs for 20 s to an hour"),
    ("README.md", "starts a web server"),
    ("README.md", "the full file benchmark"),
    ("reliability.md", "a ten-minute fuzzing run"),
    ("README.md", "the full ranges benchmark"),
}
"""(document, start of the reason) of every skipped block."""

FENCE = re.compile(r"^```(\w*)\s*$")
SKIP = re.compile(r"^<!--\s*snippet:\s*skip\b\s*(.*?)\s*-->\s*$")


@dataclass(frozen=True)
class Snippet:
    document: Path
    line: int
    language: str
    code: str
    skip: str | None

    @property
    def name(self) -> str:
        return f"{self.document.name}:{self.line}"


def snippets(document: Path) -> list[Snippet]:
    """The fenced blocks of one Markdown file, with their skip markers."""
    found = []
    lines = document.read_text(encoding="utf-8").splitlines()
    i = 0
    while i < len(lines):
        match = FENCE.match(lines[i])
        if not match:
            i += 1
            continue
        start, language = i, match.group(1)
        j = i + 1
        while j < len(lines) and not lines[j].startswith("```"):
            j += 1
        before = next((lines[k] for k in range(start - 1, -1, -1) if lines[k].strip()), "")
        marker = SKIP.match(before)
        found.append(Snippet(document, start + 1, language, "\n".join(lines[start + 1:j]),
                             marker.group(1) if marker else None))
        i = j + 1
    return found


ALL = [s for d in DOCUMENTS for s in snippets(d)]
SHELL = [s for s in ALL if s.language in ("bash", "sh")]
PYTHON_DOCS = sorted({s.document for s in ALL if s.language == "python"})


def shell_script(code: str) -> str:
    """The block with continuation lines joined and setup commands left out."""
    joined = re.sub(r"\\\n", " ", code)
    commands = []
    for line in joined.splitlines():
        parts = [p.strip() for p in line.split("&&")]
        kept = [p for p in parts if p and not any(rx.match(p) for rx in SETUP)]
        if kept:
            commands.append(" && ".join(re.sub(r"(^|\s)\.venv/bin/", r"\1", p)
                                        for p in kept))
    return "\n".join(commands)


def environment() -> dict[str, str]:
    env = dict(os.environ)
    env["PATH"] = f"{BIN}{os.pathsep}{env.get('PATH', '')}"
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "python"), env.get("PYTHONPATH", "")])
    env["MPLBACKEND"] = "Agg"
    return env


def test_snippets_were_found_and_every_skip_is_justified() -> None:
    assert len(SHELL) >= 4 and len(PYTHON_DOCS) >= 2
    skips = {(s.document.name, s.skip) for s in ALL if s.skip is not None}
    for document, reason in skips:
        assert reason, f"{document}: a skip needs a reason"
        assert any(document == d and reason.startswith(r) for d, r in ALLOWED_SKIPS), (
            document, reason)
    assert len(skips) == len(ALLOWED_SKIPS)


def test_setup_lines_are_the_only_ones_left_out() -> None:
    main_job = next(s for s in SHELL if "venv" in s.code)
    script = shell_script(main_job.code)
    assert script.startswith("subdiv refine wang-li-2018") and "pip" not in script
    assert shell_script("bash .ci/run") == ""
    joined = shell_script("subdiv show a \\\n  -p t=1")
    assert joined.split() == ["subdiv", "show", "a", "-p", "t=1"]


@pytest.mark.parametrize("snippet", SHELL, ids=[s.name for s in SHELL])
def test_shell_snippet_runs(snippet: Snippet, tmp_path: Path) -> None:
    if snippet.skip is not None:
        pytest.skip(snippet.skip)
    if not (BIN / "subdiv").exists():
        pytest.skip("the subdiv command is not installed in this environment")
    script = shell_script(snippet.code)
    (tmp_path / "benchmarks").symlink_to(ROOT / "benchmarks", target_is_directory=True)
    result = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", script], cwd=tmp_path,
                            env=environment(), capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, f"{snippet.name}\n{script}\n{result.stderr[-2000:]}"


@pytest.mark.parametrize("document", PYTHON_DOCS, ids=[d.name for d in PYTHON_DOCS])
def test_python_snippets_run(document: Path, tmp_path: Path,
                             monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("matplotlib").use("Agg")
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {"__name__": "__snippet__"}
    for snippet in snippets(document):
        if snippet.language != "python" or snippet.skip is not None:
            continue
        code = compile(snippet.code, snippet.name, "exec")
        exec(code, namespace)  # our own documentation, run as a reader would
