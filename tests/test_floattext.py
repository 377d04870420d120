"""The float formatter: separators per gap (OBJ faces), kernel and fallback agree."""

from __future__ import annotations

import numpy as np
import pytest

from subdiv.core import floattext
from subdiv.core.floattext import _python_format_rows, format_rows


@pytest.mark.parametrize("use_kernel", [True, False])
def test_separators_per_gap_write_obj_faces(monkeypatch: pytest.MonkeyPatch,
                                            use_kernel: bool) -> None:
    if not use_kernel:
        monkeypatch.setattr(floattext, "_kernel_format_table", None)
    elif floattext._kernel_format_table is None:
        pytest.skip("compiled kernel without format_table")
    faces = np.array([[1, 2, 3], [40, 500, 4_000_000]], dtype=float)
    block = np.repeat(faces, 2, axis=1)  # each index twice: vertex and normal
    text = format_rows(block, " ", "f ", "\n", 17, ["//", " "])
    want = "".join("f " + " ".join(f"{int(i)}//{int(i)}" for i in row) + "\n" for row in faces)
    assert text.decode() == want


def test_fallback_and_kernel_agree_with_separators() -> None:
    if floattext._kernel_format_table is None:
        pytest.skip("compiled kernel without format_table")
    block = np.random.default_rng(1).normal(size=(50, 4))
    for precision in (None, 5):
        seps = ["%", ";;"]  # a percent sign must not reach the fallback's % pattern raw
        assert format_rows(block, ",", "<", ">\n", precision, seps) == \
            _python_format_rows(block, ",", "<", ">\n", precision, seps)
        first = format_rows(block[:1], ",", "", "", precision, seps).decode()
        assert first.count("%") == 2 and first.count(";;") == 1
