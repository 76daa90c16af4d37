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

ROOT = Path(__file__).resolve().parents[1]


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


# --- the batched checks agree with the element-by-element ones ------------------------

def _unchecked_system(bodies, isolators, gravity=(0.0, 0.0, -9.81)):
    """A System whose own checks have not run (to show the checks what they refuse)."""
    import numpy as np

    system = object.__new__(vibiso.System)
    for key, value in (("bodies", tuple(bodies)), ("isolators", tuple(isolators)),
                       ("name", ""), ("gravity", np.asarray(gravity, dtype=float)),
                       ("load_cases", ()), ("forcing", ())):
        object.__setattr__(system, key, value)
    return system


def test_batched_scale_check_never_passes_what_the_exact_one_refuses():
    import numpy as np

    from vibiso.errors import ModelError
    from vibiso.model import system as model_system

    rng = np.random.default_rng(8)
    refused = passed = 0
    for _ in range(300):
        nbodies = int(rng.integers(1, 4))
        bodies = [vibiso.RigidBody(f"b{k}", mass=10 ** rng.uniform(-3, 50),
                                   inertia=10 ** rng.uniform(-3, 3) * np.ones(3),
                                   cog=rng.normal(size=3) * 10 ** rng.uniform(-2, 15))
                  for k in range(nbodies)]
        isolators = []
        for k in range(int(rng.integers(1, 5))):
            axes = np.linalg.qr(rng.normal(size=(3, 3)))[0]
            axes[:, 2] *= np.sign(np.linalg.det(axes))  # right-handed
            a = int(rng.integers(nbodies))
            others = [b.name for n, b in enumerate(bodies) if n != a] + ["ground"]
            isolators.append(vibiso.Isolator(
                f"i{k}", bodies[a].name, rng.normal(size=3) * 10 ** rng.uniform(-2, 15),
                stiffness=10 ** rng.uniform(0, 80, 6),
                body_b=others[int(rng.integers(len(others)))],
                axes=axes,
                loss_factor=float(rng.uniform(0, 0.2)),
                damping=10 ** rng.uniform(0, 80, 6) * (rng.uniform() < 0.5)))
        system = _unchecked_system(bodies, isolators)
        with np.errstate(over="ignore", invalid="ignore"):
            batched = model_system._within_scale(system)
            try:
                model_system._check_each_scale(system)
                exact = True
            except ModelError:
                exact = False
        assert exact or not batched
        refused += not exact
        passed += exact
    assert refused > 30 and passed > 30  # both sides of the limit were tried
