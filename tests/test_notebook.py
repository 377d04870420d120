"""The example notebook ``docs/notebook.ipynb`` runs from top to bottom and shows HTML results.

It is executed with nbclient in a temporary folder (a copy, so the repository's file is not
rewritten), with a time limit per cell.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

import subdiv

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")

NOTEBOOK = Path(__file__).resolve().parents[1] / "docs" / "notebook.ipynb"


def _outputs(nb: object, mime: str) -> list[str]:
    found = []
    for cell in nb.cells:  # type: ignore[attr-defined]
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if mime in data:
                found.append(data[mime])
    return found


def test_notebook_runs_and_shows_html(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    copy = tmp_path / NOTEBOOK.name
    shutil.copy(NOTEBOOK, copy)
    # the kernel is a new process: it must import this subdiv and draw inline figures
    package_root = str(Path(subdiv.__file__).resolve().parents[1])
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(
        [package_root, *filter(None, [os.environ.get("PYTHONPATH")])]))
    monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    nb = nbformat.read(copy, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=120, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()  # raises CellExecutionError if any cell fails
    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors
    pages = _outputs(nb, "text/html")
    # the scheme, the combined report, the sweep and the limit points show as HTML
    assert any('class="subdiv-Scheme"' in p and "$" in p for p in pages)
    assert any('class="subdiv-SchemeReport"' in p and "alpha" in p for p in pages)
    sweeps = [p for p in pages if 'class="subdiv-RegularitySweep"' in p]
    assert sweeps and "alpha" in sweeps[0] and "1/16" in sweeps[0] and "<table" in sweeps[0]
    assert any('class="subdiv-LimitEvaluation"' in p for p in pages)
    # the printed repr is one line, the printed str the command-line text
    text = "".join(o.get("text", "") for c in nb.cells for o in c.get("outputs", [])
                   if o.get("output_type") == "stream")
    assert "<Regularity four-point(w=1/16): alpha=2 exact, C^1>" in text
    assert "four-point(w=1/16): alpha = 2 in [2, 2]" in text
    assert len(_outputs(nb, "image/png")) == 2  # the alpha plot and the curve
