"""The snippets of docs/fit.md run as written, and the numbers it quotes hold."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from subdiv.plotting.fit_example import example_numbers

DOC = Path(__file__).resolve().parents[2] / "docs" / "fit.md"
BLOCKS = re.findall(r"```python\n(.*?)```", DOC.read_text(encoding="utf-8"), re.S)


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_python_snippets_run(index: int, capsys) -> None:
    exec(compile(BLOCKS[index], f"docs/fit.md block {index}", "exec"), {})
    out = capsys.readouterr().out
    if "interpolate(\"b-spline\", data)" in BLOCKS[index]:
        assert "method             fft" in out and "condition number   3" in out
    if "square = " in BLOCKS[index]:
        assert "Fraction(-1, 4)" in out and "Fraction(6, 5), Fraction(-1, 3)" in out
    if "helix" in BLOCKS[index]:
        error = float(out.splitlines()[1])
        assert 0.0015 < error < 0.0025  # "about 0.002"


def test_numbers_of_the_worked_example() -> None:
    numbers = example_numbers()
    assert round(numbers["noisy_error"], 3) == 0.042
    assert round(numbers["fit_error"], 3) == 0.008
    assert numbers["control"] == 40
    assert (DOC.parent / "figures" / "fit-example.png").is_file()
    assert np.isclose(numbers["interpolation_condition"], 3.0)
