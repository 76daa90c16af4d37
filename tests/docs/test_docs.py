"""What the README and docs/ show must be what the code does."""

import re
from pathlib import Path

import numpy as np
import pytest

import vibiso

ROOT = Path(__file__).resolve().parents[2]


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
    moment = vibiso.transmitted_forces(rafted, [0.0], "machine.Mx").resultant()[0, 3]
    assert np.round(moment.real, 2) == pytest.approx(1.11)


def test_model_file_doc_formulations_compared(rafted):
    """docs/model-file.md: the rafted example's modes and static moments, paper vs bushing."""
    from dataclasses import replace

    text = (ROOT / "docs" / "model-file.md").read_text()
    bushing = replace(rafted, isolators=tuple(
        iso if iso.grounded else replace(iso, formulation="bushing") for iso in rafted.isolators))
    paper_hz = vibiso.solve_modes(rafted).frequencies_hz
    bushing_hz = vibiso.solve_modes(bushing).frequencies_hz
    changes = [round(100 * (b / p - 1), 1) + 0.0 for p, b in zip(paper_hz, bushing_hz)]
    for n, (p, b, change) in enumerate(zip(paper_hz, bushing_hz, changes)):
        assert f"| {n + 1} | {p:.2f} | {b:.2f} | {change:+.1f} % |" in text
    assert f"shift by up to {max(changes):.1f} %" in " ".join(text.split())

    def moment_x(system, label, component=3):
        resultant = vibiso.transmitted_forces(system, [0.0], f"machine.{label}").resultant()[0]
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


def _inline_code(path: Path) -> list[str]:
    """The `code spans` of a markdown file, fenced blocks left out."""
    text = re.sub(r"```.*?```", "", path.read_text(), flags=re.S)
    return re.findall(r"`([^`\n]+)`", text)


def _resolves(dotted: str) -> bool:
    """``vibiso.a.b.name.attr``: the longest importable prefix, then attributes (or
    dataclass fields, which a class does not always have as attributes)."""
    import dataclasses
    import importlib

    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        for attr in parts[cut:]:
            fields = {f.name for f in dataclasses.fields(obj)} if dataclasses.is_dataclass(
                obj) else set()
            if not hasattr(obj, attr) and attr not in fields:
                return False
            obj = getattr(obj, attr, None)
        return True
    return False


def test_develop_md_names_only_modules_and_names_that_exist():
    """docs/develop.md: every path, vibiso.* name, Exported.attr and test it names exists."""
    import vibiso

    page = ROOT / "docs" / "develop.md"
    tests_text = "".join(p.read_text() for p in (ROOT / "tests").glob("test_*.py"))
    checked = 0
    for span in _inline_code(page):
        span = span.removesuffix("()")
        if re.fullmatch(r"[\w.-]+(/[\w.-]*)*", span) and ("/" in span or span.endswith(".py")):
            top = span.split("/")[0]
            base = ROOT if top in {"tests", "docs", "benchmarks", "examples", ".ci"} else (
                ROOT / "src" / "vibiso")
            assert (base / span).exists(), f"docs/develop.md names {span}, which does not exist"
        elif re.fullmatch(r"vibiso(\.\w+)+", span):
            assert _resolves(span), f"docs/develop.md names {span}, which does not exist"
        elif re.fullmatch(r"[A-Z]\w+\.\w+", span) and span.split(".")[0] in vibiso.__all__:
            assert _resolves(f"vibiso.{span}"), f"docs/develop.md names {span}"
        elif re.fullmatch(r"test_\w+", span):
            assert f"def {span}(" in tests_text, f"docs/develop.md names the test {span}"
        else:
            continue
        checked += 1
    assert checked >= 20  # the page is checked, not skipped


def test_develop_md_names_every_layer():
    """Each layer the architecture test enforces is in docs/develop.md's table."""
    from tests.test_architecture import LAYERS

    table = (ROOT / "docs" / "develop.md").read_text().split("## Layers")[1].split("###")[0]
    for prefixes in LAYERS:
        for prefix in prefixes:
            path = prefix.replace("vibiso", "", 1).lstrip(".").replace(".", "/")
            module = ROOT / "src" / "vibiso" / path
            name = "__init__.py" if not path else (f"{path}/" if module.is_dir() else f"{path}.py")
            assert f"`{name}`" in table, f"the layer table does not name {name}"


def test_readme_layout_names_only_what_exists():
    """The README's layout block: every file and folder it lists is there."""
    readme = (ROOT / "README.md").read_text()
    block = readme.split("## Layout")[1].split("```")[1]
    parents: list[tuple[int, Path]] = []
    named = 0
    for line in block.strip("\n").splitlines():
        entry = line.split()[0]
        indent = len(line) - len(line.lstrip())
        parents = [(i, p) for i, p in parents if i < indent]
        path = (parents[-1][1] if parents else ROOT) / entry
        assert path.exists(), f"the README's layout names {path.relative_to(ROOT)}"
        named += 1
        if entry.endswith("/"):
            parents.append((indent, path))
    assert named >= 10
