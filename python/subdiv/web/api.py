"""The JSON endpoints of ``subdiv serve`` (starlette handlers over :mod:`.service`).

Every handler reads a body of at most :data:`.service.MAX_BODY_BYTES`, runs its
computation in a worker thread under a time limit, and answers either the result or
``{"error": message}`` with a 4xx status: 400 for bad input (any ``SubdivError``), 413 for
a body or polygon over the size limits, 422 when the work would exceed its memory, time or
symbolic size budget (any ``BudgetError``), 429 when :data:`MAX_RUNNING` computations are
already running. The time limit is enforced inside the worker thread
(:func:`subdiv.core.budget.symbolic_time_limit`: the work is interrupted at the deadline);
a thread blocked outside Python code is abandoned one second later (its answer is
dropped), and the library's own budgets (memory, JSR time) bound how long it can go on.

Examples
--------
>>> from starlette.testclient import TestClient
>>> from subdiv.web.app import create_app
>>> with TestClient(create_app(), base_url="http://127.0.0.1") as client:
...     reply = client.post("/api/refine", json={"scheme": "chaikin", "levels": 1,
...                                              "points": [[0, 0], [1, 0], [1, 1]]})
>>> reply.status_code, reply.json()["count"]
(200, 6)
"""

from __future__ import annotations

import json
import threading
from collections.abc import AsyncIterator, Callable
from typing import Any

import anyio
import anyio.to_thread
from starlette.requests import ClientDisconnect, Request
from starlette.responses import JSONResponse, Response, StreamingResponse
from starlette.routing import Route

from subdiv.core.budget import symbolic, symbolic_time_limit
from subdiv.core.errors import BudgetError, SubdivError
from subdiv.web import service
from subdiv.web.service import MAX_BODY_BYTES, RequestError

__all__ = ["MAX_RUNNING", "TIME_LIMIT", "routes"]

MAX_RUNNING = 4
"""Computations running at once (abandoned ones included); more get a 429."""
TIME_LIMIT = 15.0
"""Seconds one computation may take before the request is answered with a 422."""
_slots = threading.BoundedSemaphore(MAX_RUNNING)


class WorkTimeoutError(SubdivError):
    """A computation ran past :data:`TIME_LIMIT`."""


def _status(err: SubdivError) -> int:
    if isinstance(err, RequestError):
        return err.status
    if isinstance(err, BudgetError | WorkTimeoutError):
        return 422
    return 400


def _error(err: SubdivError) -> JSONResponse:
    return JSONResponse({"error": " ".join(str(err).split())}, status_code=_status(err))


async def _body(request: Request) -> bytes:
    declared = request.headers.get("content-length")
    if declared is not None and declared.isdigit() and int(declared) > MAX_BODY_BYTES:
        raise RequestError(f"the request body is {int(declared):,} bytes; at most "
                           f"{MAX_BODY_BYTES:,} accepted", status=413)
    chunks, size = [], 0
    try:
        async for chunk in request.stream():
            size += len(chunk)
            if size > MAX_BODY_BYTES:
                raise RequestError(f"the request body is over {MAX_BODY_BYTES:,} bytes; at "
                                   f"most {MAX_BODY_BYTES:,} accepted", status=413)
            chunks.append(chunk)
    except ClientDisconnect:  # cut off (too slow) or gone: nobody reads the answer
        raise RequestError("the connection closed before the whole body arrived") from None
    return b"".join(chunks)


async def compute(func: Callable[..., Any], *args: Any, limit: float | None = None) -> Any:
    """Run ``func(*args)`` in a worker thread; give up after ``limit`` seconds."""
    slots = _slots  # the semaphore this job holds a place in, released by the job itself
    if not slots.acquire(blocking=False):
        raise RequestError(f"the server is busy with {MAX_RUNNING} computations; try again "
                           "in a moment", status=429)

    def job() -> Any:
        try:  # the deadline stops the work itself: the thread does not run on unseen
            with symbolic_time_limit(seconds, option=None, noun="the computation"), \
                    symbolic("computing the answer"):
                return func(*args)
        finally:
            slots.release()

    seconds = TIME_LIMIT if limit is None else limit
    try:  # a thread stuck outside Python code is abandoned a second after its deadline
        with anyio.fail_after(seconds + 1):
            return await anyio.to_thread.run_sync(job, abandon_on_cancel=True)
    except TimeoutError:
        raise WorkTimeoutError(f"the computation did not finish within {seconds:g} s; use a "
                               "shorter mask, fewer levels or fewer sweep points") from None


def _endpoint(func: Callable[[service.DesignRequest], Any]) -> Callable[..., Any]:
    async def handler(request: Request) -> Response:
        try:
            parsed = service.parse_request(await _body(request))
            result = await compute(func, parsed)
        except SubdivError as err:
            return _error(err)
        if isinstance(result, str | bytes):
            kind = {"csv": "text/csv", "svg": "image/svg+xml",
                    "f64": "application/octet-stream"}[parsed.format]
            return Response(result, media_type=kind)
        return JSONResponse(result)

    handler.__name__ = func.__name__
    handler.__doc__ = func.__doc__
    return handler


async def schemes(request: Request) -> Response:
    """GET /api/schemes: the catalogue (``subdiv schemes --json`` rows, extended)."""
    try:
        return JSONResponse(await compute(service.scheme_list))
    except SubdivError as err:
        return _error(err)


def _line(data: dict[str, Any]) -> bytes:
    return (json.dumps(data) + "\n").encode()


async def sweep(request: Request) -> Response:
    """POST /api/sweep: alpha(t) streamed as NDJSON, or the (u, v) C^k map as JSON."""
    try:
        parsed = service.parse_request(await _body(request))
        if len(parsed.over) == 2:
            return JSONResponse(await compute(service.uv_map, parsed, limit=30.0))
        header, line, grid = await compute(service.sweep_header, parsed)
    except SubdivError as err:
        return _error(err)

    async def lines() -> AsyncIterator[bytes]:
        yield _line(header)
        for value in grid:
            try:
                point = await compute(service.sweep_point, line, header["parameter"], value)
            except SubdivError as err:
                yield _line({"error": " ".join(str(err).split())})
                return
            yield _line(point)
        yield _line({"done": True})

    return StreamingResponse(lines(), media_type="application/x-ndjson")


async def not_found(request: Request) -> Response:
    """Any other /api/ request: 405 naming the method to use, or 404 listing the paths."""
    known = {r.path: sorted(r.methods or ()) for r in routes if isinstance(r, Route)}
    path = request.url.path
    if path in known:
        allowed = [m for m in known[path] if m != "HEAD"]
        return JSONResponse({"error": f"{path} takes {' or '.join(allowed)}, not "
                                      f"{request.method}"}, status_code=405)
    return JSONResponse({"error": f"no endpoint {path}; the API has {', '.join(known)}"},
                        status_code=404)


routes = [
    Route("/api/schemes", schemes, methods=["GET"]),
    Route("/api/stencil", _endpoint(service.stencil), methods=["POST"]),
    Route("/api/refine", _endpoint(service.refine_curve), methods=["POST"]),
    Route("/api/analyze", _endpoint(service.analyze), methods=["POST"]),
    Route("/api/regularity", _endpoint(service.regularity), methods=["POST"]),
    Route("/api/sweep", sweep, methods=["POST"]),
    Route("/api/import", _endpoint(service.import_points), methods=["POST"]),
]
routes.append(Route("/api/{rest:path}", not_found,
                    methods=["GET", "POST", "PUT", "DELETE", "PATCH"]))
