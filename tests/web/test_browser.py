"""End to end: the real uvicorn server on 127.0.0.1 and the page in Chromium (Playwright).

What the page shows is compared with what the Python API computes for the same state:
the curve (refined in the browser) with :func:`subdiv.refine`, the readout with
:func:`subdiv.hoelder_regularity` and :func:`subdiv.analysis.norms.certify`, the exported
SVG with the CLI's writer, the inline error with the library's message.
"""

from __future__ import annotations

import io
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("uvicorn")
pytest.importorskip("starlette")
sync_api = pytest.importorskip("playwright.sync_api")

import subdiv  # noqa: E402
from subdiv.analysis.norms import certify  # noqa: E402
from subdiv.io import write_points  # noqa: E402
from subdiv.web import service  # noqa: E402
from subdiv.web.app import background_server  # noqa: E402

CHROMIUM = "/usr/bin/chromium" if Path("/usr/bin/chromium").exists() else shutil.which(
    "chromium")
pytestmark = pytest.mark.skipif(
    CHROMIUM is None, reason="Chromium is not installed (apt-get install chromium); the "
                             "end-to-end tests need it, CI installs it")
FOUR_POINT_HASH = ("#scheme=four-point&params=w:1/16&points=0,0;4,0;4,3;0,3;-1,1.5"
                   "&closed=1&levels=4")


@pytest.fixture(scope="module")
def server():
    with background_server() as url:
        yield url


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as p:
        launched = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        yield launched
        launched.close()


@pytest.fixture
def page(browser, server):
    context = browser.new_context(viewport={"width": 1280, "height": 800},
                                  accept_downloads=True)
    tab = context.new_page()
    errors: list[str] = []
    tab.on("pageerror", lambda err: errors.append(str(err)))
    tab.base = server  # type: ignore[attr-defined]
    yield tab
    context.close()
    assert errors == []


def open_page(page, fragment: str = "") -> None:
    page.goto(page.base + fragment)
    settle(page)


def wait_until(page, expression: str, timeout: float = 60.0) -> None:
    """Poll ``expression`` in the page (``page.wait_for_function`` compiles its predicate
    with eval, which the page's Content-Security-Policy forbids)."""
    deadline = time.monotonic() + timeout
    while not page.evaluate(expression):
        if time.monotonic() > deadline:
            raise TimeoutError(f"{expression} did not become true within {timeout:g} s")
        page.wait_for_timeout(50)


def settle(page) -> None:
    wait_until(page, "window.designer && window.designer.settled()", 60)


def state(page) -> dict:
    return page.evaluate("JSON.parse(JSON.stringify(window.designer.state))")


def page_curve(page) -> np.ndarray:
    return np.asarray(page.evaluate("window.designer.curve()")).reshape(-1, 2)


def python_curve(st: dict) -> np.ndarray:
    scheme = subdiv.scheme(st["scheme"], **st["params"])
    return subdiv.refine(scheme, st["points"], st["levels"], closed=st["closed"],
                         boundary=st["boundary"])


def test_load_shows_the_curve_and_readout_the_python_api_gives(page):
    open_page(page)
    st = state(page)
    assert st["scheme"] == "wang-li-2018" and st["params"] == {"t": "1/2"}
    np.testing.assert_allclose(page_curve(page), python_curve(st), rtol=0, atol=1e-12)
    scheme = subdiv.scheme("wang-li-2018", t="1/2")
    alpha = float(page.get_attribute("#r-alpha", "data-alpha"))
    assert alpha == pytest.approx(subdiv.hoelder_regularity(scheme).alpha, abs=1e-12)
    smooth = page.get_attribute("#r-cert", "data-smoothness")
    assert smooth == str(certify(scheme.mask).smoothness)
    assert page.get_attribute("#r-repro", "data-degree") == str(
        subdiv.reproduction_report(scheme).reproduction_degree)
    assert page.get_attribute("#r-kind", "data-interpolatory") == "false"


def test_dragging_a_point_redraws_the_curve(page):
    open_page(page, FOUR_POINT_HASH)
    before = state(page)["points"][2]
    x, y = page.evaluate("window.designer.toScreen(window.designer.state.points[2])")
    box = page.locator("#canvas").bounding_box()
    page.mouse.move(box["x"] + x, box["y"] + y)
    page.mouse.down()
    for step in range(1, 6):
        page.mouse.move(box["x"] + x + 12 * step, box["y"] + y - 8 * step)
    page.mouse.up()
    settle(page)
    st = state(page)
    after = st["points"][2]
    assert after != before
    ax, ay = page.evaluate("window.designer.toScreen(window.designer.state.points[2])")
    assert (ax, ay) == (pytest.approx(x + 60, abs=1), pytest.approx(y - 40, abs=1))
    np.testing.assert_allclose(page_curve(page), python_curve(st), rtol=0, atol=1e-12)
    # the link keeps the exact coordinates (the shortest text of each double)
    shared = page.url.split("points=")[1].split("&")[0].replace("%2C", ",").replace("%3B", ";")
    assert [float(x) for x in shared.split(";")[2].split(",")] == after


def test_moving_the_slider_changes_curve_and_readout(page):
    open_page(page)
    alpha_before = page.get_attribute("#r-alpha", "data-alpha")
    slider = page.locator('input[type=range][data-param="t"]')
    slider.focus()
    # to the window's low end: far outside alpha's plateau around t = 1/2, so the readout
    # must change (a few arrow steps can stay on the plateau, where alpha is 4 throughout)
    page.keyboard.press("Home")
    settle(page)
    st = state(page)
    assert st["params"]["t"] != "1/2"
    scheme = subdiv.scheme("wang-li-2018", t=st["params"]["t"])
    np.testing.assert_allclose(page_curve(page), python_curve(st), rtol=0, atol=1e-12)
    alpha = float(page.get_attribute("#r-alpha", "data-alpha"))
    assert alpha != float(alpha_before)
    assert alpha == pytest.approx(subdiv.hoelder_regularity(scheme, service.WEB_JSR_BUDGET)
                                  .alpha, abs=1e-12)
    certified = certify(scheme.mask).smoothness
    assert page.get_attribute("#r-cert", "data-smoothness") == (
        "none" if certified is None else str(certified))
    assert page.input_value('input.value[data-param="t"]') == st["params"]["t"]


def test_the_javascript_refinement_matches_python_for_every_scheme(page):
    open_page(page)
    points = [[0, 0], [3, -0.6], [5.2, 1], [4.6, 3.6], [2.6, 2.4], [1.2, 4.2], [-1.4, 3.2],
              [-1.1, 1.2], [0.3, 2.0], [1.0, 1.0]]
    cases = [(e.name, service.DEFAULT_VALUES.get(e.name, {})) for e in subdiv.catalogue_entries()]
    cases += [("b-spline", {"degree": "4", "arity": "3"}),
              ("dubuc-deslauriers", {"n": "3", "arity": "4"})]
    for name, params in cases:
        st = service.stencil(service.parse_request({"scheme": name, "params": params}))
        mask = {"coeffs": st["float_coefficients"], "start": st["start"],
                "arity": st["arity"], "shift": st["grid_shift"]}
        scheme = subdiv.scheme(name, **st["params"])
        for closed, boundary in ((True, "reflect"), (False, "reflect"), (False, "linear"),
                                 (False, "interior")):
            levels = 3 if st["arity"] > 2 else 4
            got = page.evaluate("([m, p, k, c, b]) => Array.from(window.designer.refine("
                                "m, p, k, c, b))", [mask, points, levels, closed, boundary])
            want = subdiv.refine(scheme, points, levels, closed=closed, boundary=boundary)
            np.testing.assert_allclose(np.reshape(got, want.shape), want, rtol=0, atol=1e-12,
                                       err_msg=f"{name} closed={closed} {boundary}")


def test_export_svg_is_the_cli_svg_of_the_curve(page):
    open_page(page, FOUR_POINT_HASH)
    with page.expect_download() as info:
        page.click("#export-svg")
    text = Path(info.value.path()).read_text()
    st = state(page)
    out = io.StringIO()
    control = np.asarray(st["points"], dtype=float)
    write_points("-", python_curve(st), "svg", control=control, closed=st["closed"],
                 stdout=out)
    assert text == out.getvalue()
    assert text.count("<polygon") == 2  # the control polygon and the curve


def test_export_csv_and_json_then_import_restores_the_design(page, tmp_path):
    open_page(page, FOUR_POINT_HASH)
    with page.expect_download() as info:
        page.click("#export-csv")
    csv = Path(info.value.path()).read_text()
    rows = csv.splitlines()
    # 5 points of a closed polygon: the first repeated last, as subdiv writes a closed one
    assert rows[0] == "x,y" and len(rows) == 7 and rows[-1] == rows[1]
    with page.expect_download() as info:
        page.click("#export-json")
    design = tmp_path / "design.json"
    design.write_text(Path(info.value.path()).read_text())
    open_page(page)  # the default design
    page.set_input_files("#import", str(design))
    settle(page)
    st = state(page)
    assert st["scheme"] == "four-point" and st["params"] == {"w": "1/16"}
    assert st["points"] == [[0, 0], [4, 0], [4, 3], [0, 3], [-1, 1.5]]


def test_a_bad_mask_shows_the_library_message_inline(page):
    open_page(page)
    page.select_option("#scheme", "__mask__")
    settle(page)
    page.fill("#mask", "[1, 2, (3]")
    page.press("#mask", "Enter")
    page.wait_for_selector("#error:not([hidden])")
    with pytest.raises(subdiv.SubdivError) as err:
        service.stencil(service.parse_request({"mask": "[1, 2, (3]", "mask_params": "w"}))
    shown = page.text_content("#error")
    assert shown.startswith(" ".join(str(err.value).split()) + " (the curve and readout show")


def test_a_typed_mask_with_a_parameter_gets_a_slider(page):
    open_page(page)
    page.select_option("#scheme", "__mask__")
    settle(page)
    page.fill("#mask", "[-w, 0, 1/2+w, 1, 1/2+w, 0, -w]")
    page.fill("#mask-params", "w")
    page.press("#mask", "Enter")
    settle(page)
    assert page.locator('input[type=range][data-param="w"]').count() == 1
    st = state(page)
    scheme = subdiv.Scheme.from_mask(st["mask"], params=["w"]).bind(st["params"])
    want = subdiv.refine(scheme, st["points"], st["levels"])
    np.testing.assert_allclose(page_curve(page), want, rtol=0, atol=1e-12)


def test_the_comb_is_refused_where_alpha_is_at_most_two(page):
    open_page(page, FOUR_POINT_HASH)  # alpha = 2
    page.click("#comb")
    page.wait_for_selector("#comb-message:not([hidden])")
    assert "refused" in page.text_content("#comb-message")
    assert not page.is_checked("#comb")
    assert page.evaluate("window.designer.combTeeth()") == ""
    open_page(page)  # wang-li-2018 at t = 1/2: alpha = 4
    page.check("#comb")
    assert page.is_checked("#comb")
    assert page.evaluate("window.designer.combTeeth()").count("M") > 50


def test_click_adds_and_right_click_deletes_a_point(page):
    open_page(page, FOUR_POINT_HASH)
    box = page.locator("#canvas").bounding_box()
    x, y = page.evaluate("window.designer.toScreen([2, -0.6])")
    page.mouse.click(box["x"] + x, box["y"] + y)
    settle(page)
    st = state(page)
    assert len(st["points"]) == 6 and st["points"][1][0] == pytest.approx(2, abs=0.05)
    np.testing.assert_allclose(page_curve(page), python_curve(st), rtol=0, atol=1e-12)
    x, y = page.evaluate("window.designer.toScreen(window.designer.state.points[1])")
    page.mouse.click(box["x"] + x, box["y"] + y, button="right")
    settle(page)
    assert state(page)["points"] == [[0, 0], [4, 0], [4, 3], [0, 3], [-1, 1.5]]


def test_the_url_restores_the_design(page, browser):
    open_page(page, FOUR_POINT_HASH)
    page.uncheck("#closed")
    settle(page)
    shared = page.url
    other = browser.new_page()
    try:
        other.goto(shared)
        settle(other)
        assert state(other) == state(page)
        np.testing.assert_allclose(page_curve(other), python_curve(state(page)), atol=1e-12)
    finally:
        other.close()


def test_the_alpha_plot_is_clickable(page):
    open_page(page)
    wait_until(page, "document.querySelectorAll('#plot circle.dot').length >= 41", 120)
    box = page.locator("#plot").bounding_box()
    page.mouse.click(box["x"] + box["width"] * 0.3, box["y"] + box["height"] / 2)
    settle(page)
    t = float(subdiv.parse_expression(state(page)["params"]["t"]))
    assert -1.5 < t < 0.5
    assert page.locator("#plot line.marker").count() == 1
