"""No 500, ever (issue 21 item 4): random and hostile bodies posted to every endpoint get a
status below 500 and a one-line message; the cases the reliability runs found are among
the examples. Every answer says which request it answers (``X-Subdiv-Answers``)."""

from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("starlette.testclient")

from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from starlette.testclient import TestClient

import subdiv
from subdiv.web import service
from subdiv.web.app import create_app
from subdiv.web.jobs import JobPool, points_digest

ENDPOINTS = ["/api/stencil", "/api/refine", "/api/analyze", "/api/regularity", "/api/sweep",
             "/api/import"]
SURDS = "[" + ", ".join(f"sqrt({k})" for k in range(2, 258)) + "]"
HUGE = [[0, 0], [1, 1e308], [2, -1e308], [3, 1e308]]


@pytest.fixture(scope="module")
def client():
    # a short time budget: runaway examples end in seconds (a 422), not 15 s
    with TestClient(create_app(jobs=JobPool(workers=2, time_limit=3.0)),
                    base_url="http://127.0.0.1", headers={"content-type": "application/json"},
                    raise_server_exceptions=False) as c:
        yield c


def check(reply) -> None:
    """Below 500; an error is one line under "error"; the answer names its request."""
    assert reply.status_code < 500, reply.text[:500]
    assert "x-subdiv-answers" in reply.headers
    json.loads(reply.headers["x-subdiv-answers"])
    if reply.status_code >= 400:
        message = reply.json()["error"]
        assert message and "\n" not in message and "Traceback" not in message
    elif reply.headers["content-type"].startswith("application/x-ndjson"):
        for line in reply.text.splitlines():  # an error mid-stream is a line, not a 500
            assert "internal error" not in json.loads(line).get("error", "")


JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers(-2**1100, 2**1100)
    | st.floats(allow_nan=False) | st.text(max_size=12)
    | st.sampled_from([1e308, -1e308, 5e-324, 2**1024, 10**400, "1/0", "nan", "inf",
                       "sqrt(-1)", "__import__('os')", "w" * 300, "1e999999"]),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner,
                                                                max_size=4),
    max_leaves=12)
NAMED = st.sampled_from(["four-point", "chaikin", "wang-li-2018", "b-spline",
                         "dubuc-deslauriers", "tan-wang-shi-2017", "no-such", ""])
FIELD_VALUES = st.fixed_dictionaries(
    {}, optional={
        "scheme": NAMED | JSON_VALUES,
        "mask": st.sampled_from(["[1, 2, 1]/2", "[-w, 0, 1/2+w, 1, 1/2+w, 0, -w]",
                                 "[1, 3, 3, 1]/4", "[(", "[x]", "[1e400]"]) | JSON_VALUES,
        "params": st.dictionaries(st.sampled_from(["w", "t", "u", "v", "n", "degree",
                                                   "arity", "x" * 50]),
                                  JSON_VALUES | st.integers(-3, 12), max_size=3),
        "points": st.lists(st.lists(st.floats(allow_nan=False) | st.integers(),
                                    min_size=1, max_size=3), max_size=6) | JSON_VALUES,
        "levels": st.integers(-2, 70) | JSON_VALUES,
        "closed": st.booleans() | JSON_VALUES,
        "boundary": st.sampled_from(["reflect", "linear", "interior", "other"]),
        "lmax": st.integers(-1, 20) | JSON_VALUES,
        "regularity": st.booleans(),
        "arity": st.integers(0, 12),
        "over": st.sampled_from(["w", "t", ["u", "v"], ["w", "w"], "x"]) | JSON_VALUES,
        "count": st.integers(0, 300),
        "grid": st.lists(st.integers(0, 70), max_size=3),
        "format": st.sampled_from(["json", "csv", "svg", "f64", "xml"]),
        "text": st.sampled_from(["x,y\n0,0\n1,1\n", "x,y,z\n0,0,1\n1,1,2\n2,0,3\n", "1\n2\n",
                                 "{}", "[[0, 0]]", "x,y\n0,a\n", "\x00\xff"]) | JSON_VALUES,
        "other": JSON_VALUES,
    })


@settings(max_examples=120, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(body=FIELD_VALUES, path=st.sampled_from(ENDPOINTS))
@example(body={"scheme": "chaikin", "points": [[0, 2**1024], [1, 0], [2, 1]]},
         path="/api/refine")
@example(body={"scheme": "chaikin", "points": [[0, 10**400], [1, 0], [2, 1]]},
         path="/api/analyze")
@example(body={"scheme": "chaikin", "points": HUGE, "regularity": False}, path="/api/analyze")
@example(body={"scheme": "four-point", "params": {"w": "1/16"}, "points": HUGE,
               "regularity": False}, path="/api/analyze")
@example(body={"scheme": "wang-li-2018", "params": {"t": "2.2"}, "points": HUGE},
         path="/api/analyze")
@example(body={"scheme": "chaikin", "points": HUGE, "format": "svg"}, path="/api/refine")
@example(body={"regularity": False, "lmax": 1, "mask": SURDS}, path="/api/analyze")
@example(body={"scheme": "dubuc-deslauriers", "params": {"n": 50}}, path="/api/regularity")
@example(body={"scheme": "b-spline", "params": {"degree": 100}, "lmax": 14,
               "regularity": False}, path="/api/analyze")
@example(body={"scheme": "b-spline", "params": {"arity": 4}}, path="/api/analyze")
@example(body={"scheme": "four-point", "params": {"x" * 10_000: "1"}}, path="/api/stencil")
@example(body={"scheme": "chaikin", "points": [[0, 0], [1, 0], [1, 1]], "levels": 10**30},
         path="/api/refine")
@example(body={"text": "x,y,z\n0,0,1\n1,0,2\n1,1,3\n", "format": "csv"}, path="/api/import")
def test_random_and_hostile_bodies_never_get_a_500(client, body, path):
    check(client.post(path, content=json.dumps(body)))


@pytest.mark.parametrize("raw", [b"[" * 100_000, b'{"levels": NaN}', b'{"levels": Infinity}',
                                 b"\xff\xfe{}", b'{"points": [[1e400, 0]]}', b"", b"null",
                                 b'{"scheme": "chaikin",', b"1" * 5000])
@pytest.mark.parametrize("path", ENDPOINTS)
def test_raw_bodies_never_get_a_500(client, raw, path):
    check(client.post(path, content=raw))


def test_every_answer_names_the_request_it_answers(client):
    body = {"scheme": "four-point", "params": {"w": "1/16"}, "points": [[0, 0], [1, 0.5],
                                                                        [2, 0]],
            "levels": 2, "closed": False}
    for path in ("/api/stencil", "/api/refine", "/api/analyze", "/api/regularity"):
        reply = client.post(path, json=body, headers={"x-subdiv-request": "tab1:42"})
        echo = json.loads(reply.headers["x-subdiv-answers"])
        assert reply.status_code == 200 and echo["id"] == "tab1:42"
        assert echo["params"] == {"w": "1/16"} and echo["label"] == "four-point(w=1/16)"
        assert echo["points"] == {"count": 3, "crc32": points_digest(body["points"])}
        assert (echo["levels"], echo["closed"]) == (2, False)
    # an error answers its request too; a hostile id is not echoed
    reply = client.post("/api/refine", json={**body, "params": {"w": "7"}},
                        headers={"x-subdiv-request": "<script>"})
    echo = json.loads(reply.headers["x-subdiv-answers"])
    assert reply.status_code == 400 and echo["params"] == {"w": "7"} and echo["id"] is None


def test_the_digest_tells_polygons_apart():
    assert points_digest([[0, 0], [1, 0]]) != points_digest([[0, 0], [1, 1e-12]])
    assert points_digest([[0.1, 2]]) == points_digest(((0.1, 2.0),))


def test_import_says_what_it_did_with_a_third_column(client):
    reply = client.post("/api/import", json={"text": "x,y,z\n0,0,1\n1,0,2\n1,1,3\n",
                                             "format": "csv"})
    body = reply.json()
    assert reply.status_code == 200 and body["points"] == [[0, 0], [1, 0], [1, 1]]
    assert "dropped z" in body["note"] and body["closed"] is False
    body = client.post("/api/import", json={"text": "y\n3\n1\n2\n", "format": "csv"}).json()
    assert body["points"] == [[0, 3], [1, 1], [2, 2]] and "point number" in body["note"]


def test_arity_four_and_more_analyse(client):
    for arity in (4, 5, 9):
        reply = client.post("/api/analyze", json={"scheme": "b-spline",
                                                  "params": {"arity": arity},
                                                  "regularity": False})
        assert reply.status_code == 200, reply.text
        assert reply.json()["certificate"]["smoothness"] is not None
    assert service.parse_request({}).lmax is None  # the arity's own default


def test_a_million_point_curve_travels_as_floats_not_text(client):
    body = {"scheme": "chaikin", "points": [[0, 0], [1, 0], [1, 1], [0, 1]], "levels": 18}
    reply = client.post("/api/refine", json={**body, "format": "f64"})
    assert reply.status_code == 200 and len(reply.content) == 4 * 2**18 * 2 * 8
    curve = np.frombuffer(reply.content, dtype="<f8").reshape(-1, 2)
    np.testing.assert_allclose(curve[:4], subdiv.refine("chaikin", body["points"], 18)[:4])
    reply = client.post("/api/refine", json=body)  # JSON text of 10^6 points: refused
    assert reply.status_code == 422 and '"format": "f64"' in reply.json()["error"]
    assert service.MAX_TEXT_POINTS < 2**20
