"""What the README and docs/ show must be what the code does."""

import re
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent


def _python_blocks(path: Path) -> list[str]:
    return re.findall(r"```python\n(.*?)```", path.read_text(), flags=re.S)


def test_readme_python_example_runs_and_says_what_it_shows(monkeypatch):
    monkeypatch.chdir(ROOT)
    (block,) = _python_blocks(ROOT / "README.md")
    namespace: dict = {}
    exec(compile(block, "README.md", "exec"), namespace)
    modes = namespace["modes"]
    # the comment in the README quotes this description
    assert f"'{modes.descriptions[2]}'" in block
    assert namespace["h"].values.shape == (500, 2, 1)
    assert namespace["forces"].values.shape == (500, 6, 6)


def test_model_file_doc_moment_number(rafted):
    """docs/model-file.md: the rafted example passes 1.11 N m of a 1 N m moment."""
    assert "1.11 N m" in (ROOT / "docs" / "model-file.md").read_text()
    moment = rafted.transmitted_forces([0.0], "machine.Mx").resultant()[0, 3]
    assert np.round(moment.real, 2) == pytest.approx(1.11)


def test_model_file_doc_formulations_compared(rafted):
    """docs/model-file.md: the rafted example's modes and static moments, paper vs bushing."""
    from dataclasses import replace

    text = (ROOT / "docs" / "model-file.md").read_text()
    bushing = replace(rafted, isolators=tuple(
        iso if iso.grounded else replace(iso, formulation="bushing") for iso in rafted.isolators))
    paper_hz, bushing_hz = rafted.modes().frequencies_hz, bushing.modes().frequencies_hz
    changes = [round(100 * (b / p - 1), 1) + 0.0 for p, b in zip(paper_hz, bushing_hz)]
    for n, (p, b, change) in enumerate(zip(paper_hz, bushing_hz, changes)):
        assert f"| {n + 1} | {p:.2f} | {b:.2f} | {change:+.1f} % |" in text
    assert f"shift by up to {max(changes):.1f} %" in " ".join(text.split())

    def moment_x(system, label, component=3):
        resultant = system.transmitted_forces([0.0], f"machine.{label}").resultant()[0]
        return round(resultant[component].real, 2) + 0.0

    flat = " ".join(text.split())  # the prose, whatever its line breaks
    assert (f"reaches the foundation as {moment_x(rafted, 'Mx'):.2f} N m with the paper's "
            f"element and {moment_x(bushing, 'Mx'):.2f} N m with bushings") in flat
    assert (f"moment about x of {moment_x(rafted, 'Fy'):.2f} N m "
            f"({moment_x(bushing, 'Fy'):.2f} N m with bushings)") in flat
    assert (f"a 1 N m moment about z as {moment_x(rafted, 'Mz', 5):.2f} N m "
            f"({moment_x(bushing, 'Mz', 5):.2f} N m)") in flat


def test_model_file_doc_lists_every_schema_key():
    from vibiso.io import schema

    text = (ROOT / "docs" / "model-file.md").read_text()
    for entry in (schema.ModelFile, schema.BodyEntry, schema.IsolatorEntry,
                  schema.OrientationEntry, schema.AxesEntry, schema.IntermediateEntry,
                  schema.LoadCaseEntry, schema.ForcingEntry, schema.FrequencyTableEntry):
        for key in entry.model_fields:
            assert f"`{key}" in text or f"`[[{key}]]`" in text, (entry.__name__, key)
