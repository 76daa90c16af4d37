"""Start-up: ``vibiso modes`` imports only what it needs (issue 8: its start-up at most
that of ``import numpy, scipy.linalg`` plus 150 ms), and the lazy names of ``vibiso``
behave as the eagerly imported ones did."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import vibiso
from vibiso import cli
from vibiso.analysis import response

ROOT = Path(__file__).resolve().parent.parent


def test_cli_kinds_are_the_analysis_kinds():
    assert cli.KINDS == tuple(response.KINDS)


def _imported_by(code: str) -> set[str]:
    out = subprocess.run([sys.executable, "-c", code + "\nimport json, sys\n"
                          "print(json.dumps(sorted(sys.modules)))"],
                         capture_output=True, text=True, check=True, cwd=ROOT)
    return set(json.loads(out.stdout.splitlines()[-1]))


def test_modes_command_imports_no_analysis():
    example = ROOT / "examples" / "paper_two_stage.toml"
    modules = _imported_by("import contextlib, io, vibiso.cli\n"
                           "with contextlib.redirect_stdout(io.StringIO()):\n"
                           f"    assert vibiso.cli.main(['modes', {str(example)!r}]) == 0")
    assert "vibiso.engine.modes" in modules
    heavy = sorted(m for m in modules if m.startswith(("vibiso.analysis.", "vibiso.report",
                                                       "vibiso.plot", "scipy.special",
                                                       "scipy.integrate", "scipy.optimize",
                                                       "vibiso.io.foundation")))
    assert not heavy, heavy


def test_import_vibiso_imports_no_submodule_but_errors():
    modules = _imported_by("import vibiso")
    assert sorted(m for m in modules if m.startswith("vibiso")) == ["vibiso", "vibiso.errors"]


def test_lazy_names_resolve_and_stay():
    for name in vibiso.__all__:
        value = getattr(vibiso, name)
        assert vars(vibiso)[name] is value
    assert set(vibiso.__all__) <= set(dir(vibiso))
    from vibiso import System, __version__  # noqa: F401  (the from-import form)


def test_subpackages_reachable_after_a_bare_import():
    code = ("import vibiso\n"
            "assert callable(vibiso.analysis.response.load_vector)\n"
            "assert callable(vibiso.model.geometry.point_transfer)\n"
            "assert callable(vibiso.engine.rigid.rigid_motions)")
    _imported_by(code)


def test_unknown_name_is_an_attribute_error():
    try:
        vibiso.no_such_name  # noqa: B018
    except AttributeError as err:
        assert "no_such_name" in str(err)
    else:
        raise AssertionError("expected AttributeError")
