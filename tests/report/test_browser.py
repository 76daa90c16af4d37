"""The report in a real browser: headless Chromium, network off.

Needs Chromium at /usr/bin/chromium (Debian's ``chromium`` package; .ci/run
installs it) and Playwright for Python; skipped, with the reason shown, where
either is missing.
"""

import io
import shutil
from pathlib import Path

import numpy as np
import pytest

import vibiso
from tests.conftest import EXAMPLES
from vibiso.report import write_report

CHROMIUM = Path("/usr/bin/chromium")
playwright = pytest.importorskip("playwright.sync_api", reason="Playwright for Python is not "
                                 "installed (pip install playwright)")
image = pytest.importorskip("matplotlib.image", reason="matplotlib decodes the screenshots")

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not CHROMIUM.exists() or shutil.which("chromium") is None,
                       reason="no browser: /usr/bin/chromium is missing "
                       "(apt-get install chromium chromium-driver)"),
]

ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]


def _pixels(png: bytes) -> np.ndarray:
    return image.imread(io.BytesIO(png), format="png")[..., :3]


@pytest.fixture(scope="module")
def browser():
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        yield browser
        browser.close()


def _open(browser, path, viewport=(1280, 900)):
    """Load a report offline; (page, requests, errors) once the 3D view is drawn."""
    context = browser.new_context(viewport={"width": viewport[0], "height": viewport[1]},
                                  offline=True)
    requests, errors = [], []

    def only_files(route):
        if route.request.url.startswith("file:"):
            route.continue_()
        else:
            requests.append(route.request.url)
            route.abort()

    context.route("**/*", only_files)
    page = context.new_page()
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(path.as_uri())
    page.wait_for_selector("#view3d[data-ready=true]", timeout=60_000)
    page.wait_for_timeout(500)
    return page, requests, errors


@pytest.fixture(scope="module")
def page(browser, tmp_path_factory):
    path = tmp_path_factory.mktemp("report") / "r.html"
    source = EXAMPLES / "paper_rafted.toml"
    write_report(vibiso.load(source), path, source=source)
    return _open(browser, path)


def test_opens_offline_without_errors(page):
    page, requests, errors = page
    assert requests == []
    assert errors == []


def test_every_plot_is_drawn(page):
    page, _, _ = page
    expected = page.evaluate("Object.keys(JSON.parse("
                             "document.getElementById('figures-data').textContent)).length")
    drawn = page.evaluate("document.querySelectorAll('.js-plotly-plot').length")
    assert drawn == expected + 1  # and the 3D view
    lines = page.evaluate(
        "document.querySelectorAll('#fig-transmitted-0 .scatterlayer path.js-line').length")
    assert lines >= 6


def test_three_d_view_draws_and_switching_mode_changes_it(page):
    page, _, _ = page
    page.click("#mode-pause")  # stop the animation at its largest excursion
    page.select_option("#mode-select", "0")
    page.wait_for_timeout(400)
    first = _pixels(page.locator("#view3d").screenshot())
    assert first.std() > 0.02, "the 3D view is blank"
    page.select_option("#mode-select", "2")
    page.wait_for_timeout(400)
    third = _pixels(page.locator("#view3d").screenshot())
    assert np.abs(first - third).mean() > 1e-3, "switching the mode changed nothing"
    caption = page.inner_text("#mode-caption")
    assert caption.startswith("3: 6.68 Hz: z translation of machine")


@pytest.fixture(scope="module")
def hostile_page(browser, tmp_path_factory):
    from tests.hostile import hostile_model

    path = tmp_path_factory.mktemp("hostile") / "hostile.html"
    write_report(vibiso.load(hostile_model()), path)
    return _open(browser, path)


def test_hostile_names_load_with_every_plot_and_no_errors(hostile_page):
    page, requests, errors = hostile_page
    assert requests == [] and errors == []
    expected = page.evaluate("Object.keys(JSON.parse("
                             "document.getElementById('figures-data').textContent)).length")
    assert page.evaluate("document.querySelectorAll('.js-plotly-plot').length") == expected + 1
    assert page.evaluate("document.querySelectorAll('#fig-transmitted-0 .scatterlayer "
                         "path.js-line').length") >= 6


def test_hostile_names_are_text_not_elements(hostile_page):
    from tests.hostile import BODY, ISOLATOR, LOAD_CASE, NAMES, OTHER_ISOLATOR

    page, _, _ = hostile_page
    assert page.evaluate("window.__hostile") is None  # no handler or script from a name ran
    assert page.evaluate("document.querySelectorAll('img').length") == 0
    assert page.evaluate("document.querySelectorAll('a[href*=\"example.com\"]').length") == 0
    assert page.evaluate("document.querySelectorAll('main b, svg b').length") == 0
    text = page.evaluate("document.body.innerText")
    for name in NAMES:
        assert name in text, name
    # in plotly's drawings: tick labels, titles and legends hold the names as characters
    strain = page.evaluate("document.getElementById('fig-strain').textContent")
    assert ISOLATOR in strain and OTHER_ISOLATOR in strain
    assert BODY in page.evaluate("document.getElementById('fig-frf-0').textContent")
    assert page.evaluate("document.querySelectorAll('.js-plotly-plot svg a').length") == 0
    # the 3D view's mode picker, caption and the page title are text as well
    assert BODY in page.inner_text("#mode-caption") or BODY in page.evaluate(
        "Array.from(document.querySelectorAll('#mode-select option'), o => o.text).join()")
    assert LOAD_CASE in page.evaluate("document.querySelector('#static').innerText")


# --- a laptop's window (issue 13) ------------------------------------------------------

LAPTOP = (1366, 768)


@pytest.fixture(scope="module", params=["rafted", "two_stage"])
def laptop(browser, tmp_path_factory, request):
    path = tmp_path_factory.mktemp("laptop") / "r.html"
    source = EXAMPLES / f"paper_{request.param}.toml"
    write_report(vibiso.load(source), path, source=source)
    page, requests, errors = _open(browser, path, LAPTOP)
    page.click("#mode-pause")
    assert requests == []
    return request.param, page, errors


def _box(page, selector):
    return page.evaluate(f"(() => {{ const r = document.querySelector('{selector}')"
                         ".getBoundingClientRect();"
                         " return [r.left, r.top, r.right, r.bottom]; })()")


def test_at_1366x768_the_3d_view_and_its_mode_picker_fit_the_window(laptop):
    _, page, errors = laptop
    assert errors == []
    page.evaluate("document.getElementById('viewer').scrollIntoView()")
    page.wait_for_timeout(300)
    width, height = page.evaluate("[window.innerWidth, window.innerHeight]")
    assert (width, height) == LAPTOP
    edge = 1.0  # scrolling stops on whole pixels; layout has fractions of one
    for selector in ("#view3d", "#mode-select", "#mode-pause", "#viewer"):
        left, top, right, bottom = box = _box(page, selector)
        assert -edge <= left and right <= width + edge, (selector, box)
        assert -edge <= top and bottom <= height + edge, (selector, box)
    left, top, right, bottom = _box(page, "#view3d")
    assert bottom - top >= 300 and right - left >= 600  # and not shrunk to nothing


def test_at_1366x768_no_plot_overlaps_another(laptop):
    _, page, _ = laptop
    boxes = page.evaluate("Array.from(document.querySelectorAll('.figure, #view3d'), e => {"
                          " const r = e.getBoundingClientRect();"
                          " return [e.id, r.left, r.top + window.scrollY, r.right,"
                          " r.bottom + window.scrollY]; })")
    assert len(boxes) >= 5
    for n, (a, *first) in enumerate(boxes):
        assert first[2] > first[0] and first[3] > first[1], a  # drawn, not collapsed
        for b, *second in boxes[n + 1:]:
            apart = (first[2] <= second[0] or second[2] <= first[0] or first[3] <= second[1]
                     or second[3] <= first[1])
            assert apart, (a, first, b, second)


def test_the_3d_view_has_a_legend_for_its_colours_and_fills_its_box(laptop):
    name, page, _ = laptop
    legend = page.evaluate("Array.from(document.querySelectorAll('#view3d .legendtext'),"
                           " e => e.textContent)")
    expected = ["body", "isolator (p axis)", "attachment"]
    if name == "two_stage":
        expected.insert(1, "intermediate mass")
    assert legend == expected
    page.evaluate("document.getElementById('viewer').scrollIntoView()")
    page.wait_for_timeout(300)
    pixels = _pixels(page.locator("#view3d").screenshot())
    drawn = (np.abs(pixels - 1.0).max(axis=2) > 0.08).mean()
    assert drawn > 0.12, f"the model covers only {drawn:.0%} of its box"


def test_effective_mass_headers_stand_over_their_columns(laptop):
    _, page, _ = laptop
    heads = page.evaluate("Array.from(document.querySelectorAll('#modes tr.directions th'),"
                          " e => { const r = e.getBoundingClientRect(); return [r.left, r.right];"
                          " })")
    cells = page.evaluate("Array.from(document.querySelectorAll('#modes tr')[2].children)"
                          ".slice(-6).map(e => { const r = e.getBoundingClientRect();"
                          " return [r.left, r.right]; })")
    assert len(heads) == len(cells) == 6
    np.testing.assert_allclose(heads, cells, atol=0.5)
