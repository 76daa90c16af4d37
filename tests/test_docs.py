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


def test_model_file_doc_lists_every_schema_key():
    from vibiso.io import schema

    text = (ROOT / "docs" / "model-file.md").read_text()
    for entry in (schema.ModelFile, schema.BodyEntry, schema.IsolatorEntry,
                  schema.OrientationEntry, schema.AxesEntry, schema.IntermediateEntry,
                  schema.LoadCaseEntry, schema.ForcingEntry, schema.FrequencyTableEntry):
        for key in entry.model_fields:
            assert f"`{key}" in text or f"`[[{key}]]`" in text, (entry.__name__, key)
