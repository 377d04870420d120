"""The designer says what `subdiv refine` says about convergence, with the same check: a
value outside the window that does not converge is refused in those words, and a value
inside it that does not converge (or is not certified) comes back under "warnings"."""

from __future__ import annotations

import pytest

pytest.importorskip("starlette")
pytest.importorskip("starlette.testclient")

from click.testing import CliRunner
from starlette.testclient import TestClient

from subdiv.cli.main import main
from subdiv.web.app import create_app

SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(), base_url="http://127.0.0.1",
                    headers={"content-type": "application/json"},
                    raise_server_exceptions=False) as c:
        yield c


def cli_warning(*args: str) -> str:
    result = CliRunner().invoke(main, ["refine", *args, "-i", "star", "-o", "-"])
    assert result.exit_code == 0, result.stderr
    lines = [ln for ln in result.stderr.splitlines() if ln.startswith("warning: ")]
    assert len(lines) == 1, result.stderr
    return lines[0].removeprefix("warning: ")


def test_w7_is_refused_with_the_reason_it_does_not_converge(client) -> None:
    reply = client.post("/api/refine", json={"scheme": "four-point", "params": {"w": "7"},
                                             "points": SQUARE})
    assert reply.status_code == 400
    error = reply.json()["error"]
    assert error.startswith(cli_warning("four-point", "-p", "w=7") + "; w=7 is outside the "
                                                                     "window")


@pytest.mark.parametrize(("value", "says"), [("0.6", "does not converge"),
                                             ("0.49", "convergence not certified")])
def test_a_value_inside_the_window_gets_the_cli_warning(client, value, says) -> None:
    expected = cli_warning("four-point", "-p", f"w={value}")
    assert says in expected
    stencil = client.post("/api/stencil", json={"scheme": "four-point",
                                                "params": {"w": value}}).json()
    assert stencil["warnings"] == [expected]
    curve = client.post("/api/refine", json={"scheme": "four-point", "params": {"w": value},
                                             "points": SQUARE, "levels": 2}).json()
    assert curve["warnings"] == [expected] and curve["count"] == 16


def test_a_convergent_value_has_no_warnings(client) -> None:
    stencil = client.post("/api/stencil", json={"scheme": "wang-li-2018",
                                                "params": {"t": "1/2"}}).json()
    assert stencil["warnings"] == []
