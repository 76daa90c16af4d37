"""docs/shock.md: its worked example runs and prints what the page says."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "shock.md"


def test_worked_example_prints_what_the_page_says(monkeypatch):
    text = PAGE.read_text(encoding="utf-8")
    (code,) = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    expected = re.search(r"```python\n.*?```\n\n```text\n(.*?)```", text, flags=re.S).group(1)
    monkeypatch.chdir(ROOT)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(PAGE), "exec"), {})
    assert out.getvalue() == expected


def test_page_links_the_spectrum_page_and_names_what_exists():
    import vibiso
    from vibiso.analysis.shock import transient

    text = PAGE.read_text(encoding="utf-8")
    assert "(shock-spectrum.md)" in text
    for name in ("CLASSICAL_TOLERANCE", "BASIS_FACTOR", "DIRECT_LIMIT", "RESIDUAL_PERIODS",
                 "STEPS_PER_PERIOD", "PULSE_STEPS", "MAX_STEPS"):
        assert f"`{name}" in text and hasattr(transient, name)
    assert f"RESIDUAL_PERIODS = {transient.RESIDUAL_PERIODS:g}" in text
    assert f"STEPS_PER_PERIOD = {transient.STEPS_PER_PERIOD}" in text
    assert f"PULSE_STEPS = {transient.PULSE_STEPS}" in text
    assert f"BASIS_FACTOR = {transient.BASIS_FACTOR:g}" in text
    assert f"BASIS_MODES = {transient.BASIS_MODES}" in text
    assert f"{transient.DIRECT_LIMIT} DOFs" in text
    for name in ("shock_response", "ShockResponse", "Pulse", "Record", "read_record", "Point"):
        assert hasattr(vibiso, name)
