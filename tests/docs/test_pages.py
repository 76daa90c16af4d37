"""docs/report.md keeps up with the report page, and the README's screenshot is made by
the one command the README names (docs/screenshot.py)."""

import ast
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.docs.test_docs import _inline_code, _resolves

ROOT = Path(__file__).resolve().parents[2]
REPORT = ROOT / "src" / "vibiso" / "report"
DOC = ROOT / "docs" / "report.md"
CHROMIUM = Path("/usr/bin/chromium")
#: The README's screenshot stays small enough for the repository and a slow connection.
MAX_PNG_BYTES = 300_000


def _template_titles() -> list[str]:
    """The literal ``<h2>`` headings of the page's template and the sections' fragments."""
    titles = []
    for path in sorted(REPORT.glob("*.html.j2")):
        for heading in re.findall(r"<h2[^>]*>(.*?)</h2>", path.read_text(), flags=re.S):
            if "{{" not in heading:  # the sections' own titles are found below
                titles.append(" ".join(re.sub(r"<[^>]+>", "", heading).split()))
    return titles


def _section_titles() -> tuple[list[str], list[str]]:
    """(literal titles, places with a computed title) of every ``Section(...)`` in report/."""
    literal, computed = [], []
    for path in sorted(REPORT.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if not (isinstance(node, ast.Call) and getattr(node.func, "id", getattr(
                    node.func, "attr", None)) == "Section"):
                continue
            title = next((k.value for k in node.keywords if k.arg == "title"),
                         node.args[1] if len(node.args) > 1 else None)
            if isinstance(title, ast.Constant) and isinstance(title.value, str):
                literal.append(title.value)
            elif title is not None:
                computed.append(f"{path.name}:{node.lineno}")
    return literal, computed


def _missing(titles: list[str], text: str) -> list[str]:
    """The titles that are neither a heading (``##``, ``###``) nor a bold term of ``text``."""
    named = {m.strip().lower() for m in re.findall(r"^#{2,3} (.+)$", text, flags=re.M)}
    named |= {m.strip().lower() for m in re.findall(r"\*\*([^*]+)\*\*", text)}
    return [title for title in titles if title.lower() not in named]


def test_report_doc_names_every_section_of_the_page():
    titles = _template_titles()
    assert len(titles) >= 6 and "Static loads" in titles  # the template was read
    literal, computed = _section_titles()
    assert not computed, (f"a report Section's title is computed at {', '.join(computed)}; "
                          "give it a literal title, so that docs/report.md can be checked")
    missing = _missing(titles + literal, DOC.read_text())
    assert not missing, f"docs/report.md does not explain the sections {missing}"


def test_the_section_check_can_fail():
    assert _missing(["Model", "Shock"], "## Model\n\ntext **Shocks**\n") == ["Shock"]


def test_report_doc_names_only_what_exists():
    checked = 0
    for span in _inline_code(DOC):
        span = span.removesuffix("()")
        if re.fullmatch(r"vibiso(\.\w+)+", span):
            assert _resolves(span), f"docs/report.md names {span}, which does not exist"
        elif re.fullmatch(r"(Modes|EffectiveMass|TransmittedForces)\.\w+", span):
            assert _resolves(f"vibiso.{span}"), f"docs/report.md names {span}"
        elif span.startswith("docs/"):
            assert (ROOT / span).exists(), f"docs/report.md names {span}"
        else:
            continue
        checked += 1
    assert checked >= 15


def test_readme_shows_the_screenshot_and_names_its_command():
    readme = (ROOT / "README.md").read_text()
    assert "](docs/report.png)" in readme and "`python docs/screenshot.py`" in readme
    assert "(docs/report.md)" in readme and "(docs/uff.md)" in readme
    png = ROOT / "docs" / "report.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size <= MAX_PNG_BYTES


@pytest.mark.slow
@pytest.mark.skipif(not CHROMIUM.exists() or shutil.which("chromium") is None,
                    reason="no browser: /usr/bin/chromium is missing "
                    "(apt-get install chromium chromium-driver)")
def test_screenshot_script_writes_a_small_picture_of_the_report(tmp_path):
    pytest.importorskip("playwright.sync_api", reason="Playwright for Python is not installed "
                        "(pip install playwright)")
    image = pytest.importorskip("matplotlib.image", reason="matplotlib decodes the screenshot")
    out = tmp_path / "shot.png"
    run = subprocess.run([sys.executable, str(ROOT / "docs" / "screenshot.py"), "-o", str(out)],
                         capture_output=True, text=True, timeout=300, check=False)
    assert run.returncode == 0, run.stderr
    assert f"{out}:" in run.stdout
    assert 0 < out.stat().st_size <= MAX_PNG_BYTES
    pixels = image.imread(out)[..., :3]
    assert pixels.shape[:2] == (860, 1280)
    # the header bar is the page's dark blue, and the 3D view draws the bodies' blue boxes
    assert np.allclose(pixels[10, 10], np.array([0x1B, 0x26, 0x31]) / 255, atol=0.02)
    bluish = (pixels[..., 2] > pixels[..., 0] + 0.15).mean()
    assert bluish > 0.02
