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
from vibiso.report import write_report

from conftest import EXAMPLES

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


def _open(browser, path):
    """Load a report offline; (page, requests, errors) once the 3D view is drawn."""
    context = browser.new_context(viewport={"width": 1280, "height": 900}, offline=True)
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
    lines = page.evaluate("document.querySelectorAll("
                          "'#fig-transmitted-0 .scatterlayer path.js-line').length")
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
    from hostile import hostile_model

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
    from hostile import BODY, ISOLATOR, LOAD_CASE, NAMES, OTHER_ISOLATOR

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
