"""The model file's bad-input contract (issue 2, "Bad input" and item 5).

Every mistake gets one ModelError that names the file, the element
(``isolators[3] "I4"``), the key, what was wrong and what is allowed; the
message is part of the interface, so each test asserts its substantive part.
Every case is written to a real TOML file and loaded from there.
"""

from __future__ import annotations

import copy
import json
import math
import re
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import vibiso
from vibiso import AnalysisError, ModelError, RigidBodyModeWarning

INF, NAN = math.inf, math.nan
STIFFNESS = [1.0e6, 2.0e5, 3.0e5, 1.0e3, 2.0e3, 3.0e3]
BODY = 'bodies[0] "machine"'
I4 = 'isolators[3] "I4"'


# ---------------------------------------------------------------------------
# Helpers: minimal valid models, a small TOML writer, and the error assertion
# ---------------------------------------------------------------------------

def single_stage() -> dict[str, Any]:
    """A machine on four vertical isolators to the ground."""
    corners = [(1.0, 0.5), (1.0, -0.5), (-1.0, 0.5), (-1.0, -0.5)]
    return {
        "name": "machine on four mounts",
        "bodies": [{"name": "machine", "mass": 1000.0, "inertia": [100.0, 200.0, 250.0],
                    "cog": [0.0, 0.0, 0.5]}],
        "isolators": [{"name": f"I{n + 1}", "body_a": "machine", "point_a": [x, y, 0.0],
                       "stiffness": list(STIFFNESS)}
                      for n, (x, y) in enumerate(corners)],
    }


def two_stage() -> dict[str, Any]:
    """The same machine on four two-stage isolators."""
    model = single_stage()
    for entry in model["isolators"]:
        entry["intermediate"] = {"mass": 10.0, "inertia": [0.1, 0.2, 0.25]}
    return model


def changed(model: dict[str, Any], *path: Any, value: Any = None,
            delete: bool = False) -> dict[str, Any]:
    """A deep copy of ``model`` with the entry at ``path`` set (or deleted)."""
    out = copy.deepcopy(model)
    parent = out
    for part in path[:-1]:
        parent = parent[part]
    if delete:
        del parent[path[-1]]
    else:
        parent[path[-1]] = value
    return out


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string for the names used here
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + " }"
    raise TypeError(f"no TOML for {value!r}")


def to_toml(model: dict[str, Any]) -> str:
    """The model as a TOML file: lists of tables as [[...]], everything else inline."""
    lines, tables = [], []
    for key, value in model.items():
        if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            tables.append((key, value))
        else:
            lines.append(f"{key} = {_toml_value(value)}")
    for key, entries in tables:
        for entry in entries:
            lines += ["", f"[[{key}]]", *(f"{k} = {_toml_value(v)}" for k, v in entry.items())]
    return "\n".join(lines) + "\n"


def write(tmp_path: Path, model: dict[str, Any] | str) -> Path:
    path = tmp_path / "model.toml"
    path.write_text(model if isinstance(model, str) else to_toml(model), encoding="utf-8")
    return path


def expect_error(tmp_path: Path, model: dict[str, Any] | str, where: str,
                 message: str) -> ModelError:
    """Loading ``model`` from a file raises one ModelError reading
    ``<file>: <where>: <message...>``; ``message`` is a regular expression."""
    path = write(tmp_path, model)
    with pytest.raises(ModelError, match="^" + re.escape(f"{path}: {where}: ") + message) as info:
        vibiso.load(path)
    assert info.value.file == str(path)
    return info.value


def cases(*rows: tuple[Any, ...], value: bool = True) -> list[Any]:
    """``pytest.param`` rows named by the key path (and the value written there)."""
    def name(row: tuple[Any, ...]) -> str:
        path = ".".join(map(str, row[0]))
        return f"{path}={row[1]!r}"[:50] if value else path
    return [pytest.param(*row, id=name(row)) for row in rows]


def test_toml_writer_round_trips() -> None:
    """The helper writes what tomllib reads back unchanged (it is test equipment)."""
    for model in (single_stage(), two_stage()):
        assert tomllib.loads(to_toml(model)) == model


# ---------------------------------------------------------------------------
# Valid files load, and their values arrive unchanged
# ---------------------------------------------------------------------------

def test_minimal_valid_file_loads_with_values_unchanged(tmp_path: Path) -> None:
    model = single_stage()
    model["bodies"][0]["inertia"] = [100.0, 200.0, 250.0, 10.0, -5.0, 3.0]
    model["isolators"][0]["orientation"] = {"rotations_deg": [["x", 30.0]]}
    model["isolators"][1]["point_b"] = [1.0, -0.5, -0.1]
    model["isolators"][1]["damping"] = [10.0, 20.0, 30.0, 1.0, 2.0, 3.0]
    model["isolators"][2]["loss_factor"] = 0.05
    system = vibiso.load(write(tmp_path, model))

    assert system.name == "machine on four mounts"
    assert system.dof_labels == ("machine.x", "machine.y", "machine.z",
                                 "machine.rx", "machine.ry", "machine.rz")
    body = system.body("machine")
    assert body.mass == 1000.0
    np.testing.assert_array_equal(body.cog, [0.0, 0.0, 0.5])
    # [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] with Ixy = integral of xy dm: the tensor holds -Ixy.
    np.testing.assert_array_equal(body.inertia, [[100.0, -10.0, -3.0],
                                                 [-10.0, 200.0, 5.0],
                                                 [-3.0, 5.0, 250.0]])
    i1, i2, i3, i4 = system.isolators
    assert [i.name for i in system.isolators] == ["I1", "I2", "I3", "I4"]
    assert all(i.body_a == "machine" and i.body_b == "ground" for i in system.isolators)
    np.testing.assert_array_equal(i1.point_a, [1.0, 0.5, 0.0])
    np.testing.assert_array_equal(i1.point_b, i1.point_a)  # point_b defaults to point_a
    np.testing.assert_array_equal(i2.point_b, [1.0, -0.5, -0.1])
    np.testing.assert_array_equal(i4.stiffness, np.diag(STIFFNESS))
    np.testing.assert_array_equal(i2.damping, np.diag([10.0, 20.0, 30.0, 1.0, 2.0, 3.0]))
    np.testing.assert_array_equal(i4.damping, np.zeros((6, 6)))
    assert (i3.loss_factor, i4.loss_factor) == (0.05, 0.0)
    # Unrotated: p = z, q = x, r = y; +30 deg about x turns p towards -y.
    np.testing.assert_array_equal(i4.axes, [[0, 1, 0], [0, 0, 1], [1, 0, 0]])
    s, c = math.sin(math.radians(30)), math.cos(math.radians(30))
    np.testing.assert_allclose(i1.axes, [[0, 1, 0], [-s, 0, c], [c, 0, s]], atol=1e-15)


def test_matrix_forms_load_unchanged(tmp_path: Path) -> None:
    """A 3x3 inertia tensor and a 6x6 stiffness arrive as written."""
    tensor = [[100.0, -10.0, 0.0], [-10.0, 200.0, 0.0], [0.0, 0.0, 250.0]]
    stiffness = np.diag(STIFFNESS)
    stiffness[0, 1] = stiffness[1, 0] = 1.0e5
    model = changed(single_stage(), "bodies", 0, "inertia", value=tensor)
    model = changed(model, "isolators", 0, "stiffness", value=stiffness.tolist())
    model = changed(model, "isolators", 1, "orientation",
                    value={"axes": {"p": [0.0, 0.0, 2.0], "q": [3.0, 0.0, 0.0]}})
    system = vibiso.load(write(tmp_path, model))
    np.testing.assert_array_equal(system.body("machine").inertia, tensor)
    np.testing.assert_array_equal(system.isolators[0].stiffness, stiffness)
    np.testing.assert_array_equal(system.isolators[1].axes, [[0, 1, 0], [0, 0, 1], [1, 0, 0]])


def test_minimal_two_stage_file_loads_with_values_unchanged(tmp_path: Path) -> None:
    lower = [5.0e5, 1.0e5, 1.5e5, 5.0e2, 1.0e3, 1.5e3]
    model = changed(two_stage(), "isolators", 0, "lower_stiffness", value=lower)
    system = vibiso.load(write(tmp_path, model))
    assert [b.name for b in system.bodies] == ["machine", "I1.mass", "I2.mass", "I3.mass",
                                               "I4.mass"]
    assert system.dof_labels[6:12] == tuple(f"I1.mass.{d}" for d in
                                            ("x", "y", "z", "rx", "ry", "rz"))
    mass = system.body("I1.mass")
    assert mass.mass == 10.0
    np.testing.assert_array_equal(mass.cog, [1.0, 0.5, 0.0])  # at point_a by default
    np.testing.assert_array_equal(mass.inertia, np.diag([0.1, 0.2, 0.25]))
    springs = {iso.name: iso for iso in system.isolators}
    assert (springs["I1.upper"].body_a, springs["I1.upper"].body_b) == ("machine", "I1.mass")
    assert (springs["I1.lower"].body_a, springs["I1.lower"].body_b) == ("I1.mass", "ground")
    np.testing.assert_array_equal(springs["I1.upper"].stiffness, np.diag(STIFFNESS))
    np.testing.assert_array_equal(springs["I1.lower"].stiffness, np.diag(lower))
    # Without lower_stiffness the lower spring is the upper one.
    np.testing.assert_array_equal(springs["I2.lower"].stiffness, np.diag(STIFFNESS))


def test_errors_are_value_errors_and_dicts_have_no_file() -> None:
    model = changed(single_stage(), "bodies", 0, "mass", value=-1.0)
    with pytest.raises(ValueError, match=r'^bodies\[0\] "machine"\.mass: must be > 0'):
        vibiso.load(model)


# ---------------------------------------------------------------------------
# TOML syntax
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("text, message", [
    ('name = "x"\n[[bodies]]\nname = \nmass = 1.0\n', r".+ \(at line 3, column \d+\)"),
    ('[[bodies]]\nname = "machine"\nmass = 1.0\nmass = 2.0\n',
     r".+ \(at line 4, column \d+\)"),
    ('[[bodies]]\nname = "machine\nmass = 1.0\n', r".+ \(at line 2, column \d+\)"),
    # Python 3.11's tomllib gives no line for this one; the loader names the last line.
    ('[[bodies]]\ninertia = [1.0, 2.0, 3.0\n\n',
     r".+ \(at end of document, after line 2\)"),
], ids=["missing value", "duplicate key", "unclosed string", "unclosed array"])
def test_toml_syntax_error_gives_line(tmp_path: Path, text: str, message: str) -> None:
    path = write(tmp_path, text)
    with pytest.raises(ModelError, match="^" + re.escape(f"{path}: TOML syntax error: ")
                       + message + "$"):
        vibiso.load(path)


def test_unreadable_file_names_it(tmp_path: Path) -> None:
    path = tmp_path / "absent.toml"
    with pytest.raises(ModelError, match="^" + re.escape(f"{path}: cannot read the model file")):
        vibiso.load(path)


# ---------------------------------------------------------------------------
# Structure: unknown keys, missing keys, wrong types
# ---------------------------------------------------------------------------

ISOLATOR_KEYS = ("name, body_a, point_a, body_b, point_b, stiffness, orientation, loss_factor, "
                 "damping, intermediate, lower_stiffness, lower_loss_factor, lower_damping")


@pytest.mark.parametrize("path, value, where, message", [
    (("bodys",), [], "bodys",
     r'unknown key \(did you mean "bodies"\?\); allowed keys: name, bodies, isolators'),
    (("bodies", 0, "cg"), [0.0, 0.0, 0.0], f"{BODY}.cg",
     r'unknown key \(did you mean "cog"\?\); allowed keys: name, mass, inertia, cog'),
    (("isolators", 3, "stifness"), STIFFNESS, f"{I4}.stifness",
     r'unknown key \(did you mean "stiffness"\?\); allowed keys: ' + re.escape(ISOLATOR_KEYS)),
    (("isolators", 3, "orientation"), {"rotation_deg": [["x", 30.0]]},
     f"{I4}.orientation.rotation_deg",
     r'unknown key \(did you mean "rotations_deg"\?\); allowed keys: rotations_deg, axes, matrix'),
    (("isolators", 3, "orientation"), {"axes": {"p": [0, 0, 1], "q": [1, 0, 0], "r": [0, 1, 0]}},
     f"{I4}.orientation.axes.r", r"unknown key; allowed keys: p, q"),
    (("isolators", 3, "intermediate", "inertias"), [1.0, 1.0, 1.0],
     f"{I4}.intermediate.inertias",
     r'unknown key \(did you mean "inertia"\?\); allowed keys: mass, inertia, cog'),
], ids=["top level", "body", "isolator", "orientation", "orientation.axes", "intermediate"])
def test_unknown_key_suggests_nearest(tmp_path, path, value, where, message) -> None:
    expect_error(tmp_path, changed(two_stage(), *path, value=value), where, message)


def test_misspelt_required_key_is_reported_as_unknown(tmp_path: Path) -> None:
    """"mas" for "mass" is both an unknown and a missing key; the unknown one helps more."""
    model = changed(single_stage(), "bodies", 0, "mass", delete=True)
    model = changed(model, "bodies", 0, "mas", value=1000.0)
    expect_error(tmp_path, model, f"{BODY}.mas", r'unknown key \(did you mean "mass"\?\)')


@pytest.mark.parametrize("path, where", cases(
    (("bodies",), "bodies"),
    (("bodies", 0, "mass"), f"{BODY}.mass"),
    (("bodies", 0, "inertia"), f"{BODY}.inertia"),
    (("bodies", 0, "name"), "bodies[0].name"),
    (("isolators", 3, "stiffness"), f"{I4}.stiffness"),
    (("isolators", 3, "body_a"), f"{I4}.body_a"),
    (("isolators", 3, "point_a"), f"{I4}.point_a"),
    (("isolators", 3, "name"), "isolators[3].name"),
    (("isolators", 3, "intermediate", "mass"), f"{I4}.intermediate.mass"),
    (("isolators", 3, "intermediate", "inertia"), f"{I4}.intermediate.inertia"),
    value=False))
def test_missing_required_key(tmp_path, path, where) -> None:
    expect_error(tmp_path, changed(two_stage(), *path, delete=True), where,
                 "missing required key$")


def test_missing_axis_in_orientation_axes(tmp_path: Path) -> None:
    model = changed(single_stage(), "isolators", 3, "orientation", value={"axes": {"p": [0, 0, 1]}})
    expect_error(tmp_path, model, f"{I4}.orientation.axes.q", "missing required key$")


@pytest.mark.parametrize("path, value, where, message", cases(
    (("bodies", 0, "mass"), "heavy", f"{BODY}.mass",
     r"input should be a valid number, got 'heavy'"),
    (("bodies", 0, "mass"), True, f"{BODY}.mass", r"input should be a valid number, got True"),
    (("isolators", 3, "loss_factor"), "0.1", f"{I4}.loss_factor",
     r"input should be a valid number, got '0.1'"),
    (("isolators", 3, "intermediate", "mass"), "10", f"{I4}.intermediate.mass",
     r"input should be a valid number, got '10'"),
    (("bodies", 0, "name"), 5, "bodies[0].name", r"input should be a valid string, got 5"),
    (("isolators", 3, "body_a"), 1, f"{I4}.body_a", r"input should be a valid string, got 1"),
    (("bodies", 0, "cog"), "origin", f"{BODY}.cog", r"input should be a valid list, got 'origin'"),
    (("isolators", 3, "stiffness"), [1e6, "stiff", 1.0, 1.0, 1.0, 1.0], f"{I4}.stiffness",
     r"expected numbers, got a string \('stiff'\)"),
    # numpy would quietly read these as numbers; the file is wrong all the same.
    (("isolators", 3, "point_a"), ["1.0", 0.0, 0.0], f"{I4}.point_a",
     r"expected numbers, got a string \('1.0'\)"),
    (("isolators", 3, "damping"), [True, 0.0, 0.0, 0.0, 0.0, 0.0], f"{I4}.damping",
     r"expected numbers, got a boolean \(True\)"),
    (("bodies", 0, "inertia"), [[100.0, 0.0, 0.0], [0.0, "200", 0.0], [0.0, 0.0, 250.0]],
     f"{BODY}.inertia", r"expected numbers, got a string \('200'\)"),
    (("isolators", 3, "intermediate", "cog"), [0.0, 0.0, "up"], f"{I4}.intermediate.cog",
     r"expected numbers, got a string \('up'\)"),
    (("isolators", 3, "orientation"), {"rotations_deg": [["x", "30"]]},
     f"{I4}.orientation.rotations_deg[0]", r"expected numbers, got a string \('30'\)"),
    (("isolators", 3, "orientation"), "tilted", f"{I4}.orientation",
     r"expected a table \(key = value pairs\), got 'tilted'"),
    (("isolators", 3), 5, "isolators[3]", r"expected a table \(key = value pairs\), got 5"),
    (("bodies",), "machine", "bodies", r"input should be a valid list, got 'machine'"),
))
def test_wrong_type(tmp_path, path, value, where, message) -> None:
    expect_error(tmp_path, changed(two_stage(), *path, value=value), where, message)


# ---------------------------------------------------------------------------
# Array lengths and shapes
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("path, value, where, message", cases(
    (("bodies", 0, "cog"), [0.0, 0.0], f"{BODY}.cog", "expected 3 values, got 2 values"),
    (("bodies", 0, "inertia"), [100.0, 200.0], f"{BODY}.inertia",
     re.escape("expected [Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or a 3x3 tensor, "
               "got 2 values")),
    (("bodies", 0, "inertia"), [[1.0, 0.0], [0.0, 1.0]], f"{BODY}.inertia",
     r"expected .* or a 3x3 tensor, got an array of shape 2x2"),
    (("isolators", 3, "point_a"), [1.0, 0.5], f"{I4}.point_a", "expected 3 values, got 2 values"),
    (("isolators", 3, "point_b"), [1.0, 0.5, 0.0, 0.0], f"{I4}.point_b",
     "expected 3 values, got 4 values"),
    (("isolators", 3, "stiffness"), STIFFNESS[:5], f"{I4}.stiffness",
     "expected 6 values or a 6x6 matrix, got 5 values"),
    (("isolators", 3, "stiffness"), [STIFFNESS] * 5, f"{I4}.stiffness",
     "expected 6 values or a 6x6 matrix, got an array of shape 5x6"),
    (("isolators", 3, "stiffness"), [STIFFNESS] * 5 + [STIFFNESS[:5]], f"{I4}.stiffness",
     r"expected rows of equal length"),
    (("isolators", 3, "damping"), [1.0] * 7, f"{I4}.damping",
     "expected 6 values or a 6x6 matrix, got 7 values"),
    (("isolators", 3, "lower_stiffness"), STIFFNESS[:4], f"{I4}.lower_stiffness",
     "expected 6 values or a 6x6 matrix, got 4 values"),
    (("isolators", 3, "lower_damping"), [1.0] * 3, f"{I4}.lower_damping",
     "expected 6 values or a 6x6 matrix, got 3 values"),
    (("isolators", 3, "intermediate", "inertia"), [0.1, 0.2], f"{I4}.intermediate.inertia",
     r"expected \[Ixx, Iyy, Izz\], .* got 2 values"),
    (("isolators", 3, "intermediate", "cog"), [0.0], f"{I4}.intermediate.cog",
     "expected 3 values, got 1 values"),
    (("isolators", 3, "orientation"), {"matrix": [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]},
     f"{I4}.orientation.matrix", "expected a 3x3 matrix, got an array of shape 2x3"),
    (("isolators", 3, "orientation"), {"matrix": [1.0, 0.0, 0.0]},
     f"{I4}.orientation.matrix", "expected a 3x3 matrix, got 3 values"),
    (("isolators", 3, "orientation"), {"axes": {"p": [0.0, 1.0], "q": [1.0, 0.0, 0.0]}},
     f"{I4}.orientation.axes.p", "expected 3 values, got 2 values"),
    (("isolators", 3, "orientation"), {"axes": {"p": [0.0, 0.0, 1.0], "q": [1.0, 0, 0, 0]}},
     f"{I4}.orientation.axes.q", "expected 3 values, got 4 values"),
))
def test_wrong_array_length(tmp_path, path, value, where, message) -> None:
    expect_error(tmp_path, changed(two_stage(), *path, value=value), where, message)


# ---------------------------------------------------------------------------
# Non-finite numbers (TOML has inf and nan)
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("path, value, where, message", cases(
    (("bodies", 0, "mass"), INF, f"{BODY}.mass", "input should be a finite number, got inf"),
    (("bodies", 0, "mass"), NAN, f"{BODY}.mass", "input should be a finite number, got nan"),
    (("isolators", 3, "intermediate", "mass"), NAN, f"{I4}.intermediate.mass",
     "input should be a finite number, got nan"),
    (("isolators", 3, "loss_factor"), INF, f"{I4}.loss_factor",
     "input should be a finite number, got inf"),
    (("isolators", 3, "lower_loss_factor"), NAN, f"{I4}.lower_loss_factor",
     "input should be a finite number, got nan"),
    (("isolators", 3, "stiffness"), [1e6, INF, 1.0, 1.0, 1.0, 1.0], f"{I4}.stiffness",
     r"values must be finite, got \[1000000.0, inf,"),
    (("isolators", 3, "point_a"), [1.0, NAN, 0.0], f"{I4}.point_a",
     r"values must be finite, got \[1.0, nan, 0.0\]"),
    (("isolators", 3, "point_b"), [1.0, 0.5, -INF], f"{I4}.point_b", "values must be finite"),
    (("isolators", 3, "damping"), [NAN] * 6, f"{I4}.damping", "values must be finite"),
    (("isolators", 3, "lower_stiffness"), [1e6, 1e6, INF, 1.0, 1.0, 1.0],
     f"{I4}.lower_stiffness", "values must be finite"),
    (("bodies", 0, "cog"), [0.0, 0.0, -INF], f"{BODY}.cog", "values must be finite"),
    (("bodies", 0, "inertia"), [100.0, NAN, 250.0], f"{BODY}.inertia", "values must be finite"),
    (("isolators", 3, "intermediate", "inertia"), [INF, 0.2, 0.25],
     f"{I4}.intermediate.inertia", "values must be finite"),
    (("isolators", 3, "orientation"), {"rotations_deg": [["x", INF]]},
     f"{I4}.orientation.rotations_deg[0]", "values must be finite"),
    (("isolators", 3, "orientation"), {"matrix": [[NAN, 0, 0], [0, 1, 0], [0, 0, 1]]},
     f"{I4}.orientation.matrix", "values must be finite"),
))
def test_non_finite_number(tmp_path, path, value, where, message) -> None:
    expect_error(tmp_path, changed(two_stage(), *path, value=value), where, message)


# ---------------------------------------------------------------------------
# Physics of the values: mass, inertia, stiffness, damping, loss factor
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("path, value, where", cases(
    (("bodies", 0, "mass"), 0.0, f"{BODY}.mass"),
    (("bodies", 0, "mass"), -1000.0, f"{BODY}.mass"),
    (("isolators", 3, "intermediate", "mass"), 0.0, f"{I4}.intermediate.mass"),
    (("isolators", 3, "intermediate", "mass"), -10.0, f"{I4}.intermediate.mass"),
))
def test_mass_must_be_positive(tmp_path, path, value, where) -> None:
    expect_error(tmp_path, changed(two_stage(), *path, value=value), where,
                 f"must be > 0, got {value:g}$")


@pytest.mark.parametrize("value, message", [
    ([[100.0, 5.0, 0.0], [0.0, 200.0, 0.0], [0.0, 0.0, 250.0]],
     "a 3x3 inertia tensor must be symmetric"),
    ([100.0, -200.0, 250.0], r"the inertia tensor must be positive definite \(principal "
                             r"moments -200, 100, 250\)"),
    ([[100.0, 0.0, 0.0], [0.0, 200.0, 0.0], [0.0, 0.0, 0.0]],
     r"the inertia tensor must be positive definite \(principal moments 0, 100, 200\)"),
    # products of inertia so large that the tensor is indefinite
    ([100.0, 200.0, 250.0, 200.0, 0.0, 0.0], "the inertia tensor must be positive definite"),
    ([100.0, 100.0, 250.0], r"principal moments violate the triangle inequality "
                            r"\(250 > 100 \+ 100\).*Ixx \+ Iyy >= Izz"),
    ([400.0, 100.0, 250.0],
     r"principal moments violate the triangle inequality \(400 > 100 \+ 250\)"),
    # the diagonal satisfies it, the principal moments (10, 150, 190) do not
    ([100.0, 100.0, 150.0, 90.0, 0.0, 0.0],
     r"principal moments violate the triangle inequality \(190 > 10 \+ 150\)"),
    ([[100.0, 0.0, 0.0], [0.0, 100.0, 0.0], [0.0, 0.0, 300.0]],
     r"principal moments violate the triangle inequality \(300 > 100 \+ 100\)"),
], ids=["3x3 not symmetric", "negative moment", "zero moment", "6 values not definite",
        "triangle Izz", "triangle Ixx", "triangle with products", "triangle 3x3"])
def test_body_inertia_invalid(tmp_path, value, message) -> None:
    expect_error(tmp_path, changed(single_stage(), "bodies", 0, "inertia", value=value),
                 f"{BODY}.inertia", message)


def test_intermediate_inertia_invalid(tmp_path: Path) -> None:
    model = changed(two_stage(), "isolators", 3, "intermediate", "inertia", value=[0.1, 0.1, 0.3])
    expect_error(tmp_path, model, f"{I4}.intermediate.inertia",
                 r"principal moments violate the triangle inequality \(0.3 > 0.1 \+ 0.1\)")


NEGATIVE = [1e6, -2.0e5, 3.0e5, 1.0e3, 2.0e3, 3.0e3]


@pytest.mark.parametrize("base, key, value, message", [
    (single_stage, "stiffness", NEGATIVE, "stiffness must be >= 0 along every axis, got -200000"),
    (single_stage, "damping", [0.0, 0.0, -5.0, 0.0, 0.0, 0.0],
     "damping must be >= 0 along every axis, got -5"),
    (single_stage, "loss_factor", -0.1, "must be >= 0, got -0.1"),
    (two_stage, "stiffness", NEGATIVE, "stiffness must be >= 0 along every axis, got -200000"),
    (two_stage, "damping", [0.0, 0.0, -5.0, 0.0, 0.0, 0.0],
     "damping must be >= 0 along every axis, got -5"),
    (two_stage, "loss_factor", -0.1, "must be >= 0, got -0.1"),
    (two_stage, "lower_stiffness", NEGATIVE,
     "stiffness must be >= 0 along every axis, got -200000"),
    (two_stage, "lower_damping", [0.0, 0.0, -5.0, 0.0, 0.0, 0.0],
     "damping must be >= 0 along every axis, got -5"),
    (two_stage, "lower_loss_factor", -0.1, "must be >= 0, got -0.1"),
], ids=[f"{stage}-{key}" for stage in ("single", "two-stage")
        for key in ("stiffness", "damping", "loss_factor")]
    + ["two-stage-lower_stiffness", "two-stage-lower_damping", "two-stage-lower_loss_factor"])
def test_negative_stiffness_damping_or_loss_factor(tmp_path, base, key, value, message) -> None:
    """The lower spring's mistakes read lower_<key>; the upper spring's read <key>."""
    expect_error(tmp_path, changed(base(), "isolators", 3, key, value=value),
                 f"{I4}.{key}", message + "$")


def _six_by_six(off_diagonal: float, symmetric: bool = True) -> list[list[float]]:
    matrix = np.diag([1.0e6] * 6)
    matrix[0, 1] = off_diagonal
    matrix[1, 0] = off_diagonal if symmetric else 0.0
    return matrix.tolist()


@pytest.mark.parametrize("key", ["stiffness", "damping", "lower_stiffness", "lower_damping"])
def test_six_by_six_not_symmetric(tmp_path, key) -> None:
    what = key.removeprefix("lower_")
    expect_error(tmp_path, changed(two_stage(), "isolators", 3, key,
                                   value=_six_by_six(1.0e5, symmetric=False)),
                 f"{I4}.{key}", f"a 6x6 {what} matrix must be symmetric$")


@pytest.mark.parametrize("key", ["stiffness", "damping", "lower_stiffness", "lower_damping"])
def test_six_by_six_not_positive_semi_definite(tmp_path, key) -> None:
    what = key.removeprefix("lower_")
    expect_error(tmp_path, changed(two_stage(), "isolators", 3, key, value=_six_by_six(2.0e6)),
                 f"{I4}.{key}",
                 rf"a 6x6 {what} matrix must be positive semi-definite "
                 r"\(its lowest eigenvalue is -1e\+06\)")


# ---------------------------------------------------------------------------
# Orientation
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("orientation, key, message", [
    ({"matrix": [[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]}, "orientation.matrix",
     r"the axes matrix must be orthonormal \(columns p, q, r of unit length"),
    ({"matrix": [[1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]}, "orientation.matrix",
     "the axes matrix must be orthonormal"),
    ({"matrix": [[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]]}, "orientation.matrix",
     r"the axes must be right-handed \(p x q = r\); these are left-handed"),
    ({"axes": {"p": [0.0, 0.0, 1.0], "q": [1.0, 0.0, 1.0]}}, "orientation.axes",
     "p and q must be perpendicular; they are 45 deg apart"),
    ({"axes": {"p": [0.0, 0.0, 1.0], "q": [0.0, 0.0, 0.0]}}, "orientation.axes.q",
     "must not be the zero vector"),
    ({"rotations_deg": [["x", 30.0], ["w", 10.0]]}, "orientation.rotations_deg[1]",
     'unknown axis "w"; the axis is "x", "y" or "z"'),
    ({"rotations_deg": ["x", 30.0]}, "orientation.rotations_deg[0]",
     re.escape('expected ["x"|"y"|"z", angle_deg], got \'x\'')),
    ({"rotations_deg": [["x", 30.0, 0.0]]}, "orientation.rotations_deg[0]",
     re.escape('expected ["x"|"y"|"z", angle_deg], got [\'x\', 30.0, 0.0]')),
    ({"rotations_deg": [["x"]]}, "orientation.rotations_deg[0]",
     re.escape('expected ["x"|"y"|"z", angle_deg]')),
    ({"rotations_deg": "x30"}, "orientation.rotations_deg",
     "input should be a valid list, got 'x30'"),
    ({"rotations_deg": [["x", 30.0]], "matrix": np.eye(3).tolist()}, "orientation",
     "give exactly one of rotations_deg, axes, matrix; got rotations_deg, matrix"),
    ({"rotations_deg": [["x", 30.0]], "axes": {"p": [0, 0, 1], "q": [1, 0, 0]},
      "matrix": np.eye(3).tolist()}, "orientation",
     "give exactly one of rotations_deg, axes, matrix; got rotations_deg, axes, matrix"),
], ids=["not unit length", "not perpendicular columns", "left-handed", "p q not perpendicular",
        "zero q", "unknown axis", "flat rotation", "three entries", "one entry", "not a list",
        "two ways", "three ways"])
def test_orientation_invalid(tmp_path, orientation, key, message) -> None:
    expect_error(tmp_path, changed(single_stage(), "isolators", 3, "orientation",
                                   value=orientation),
                 f"{I4}.{key}", message)


def test_two_stage_orientation_invalid(tmp_path: Path) -> None:
    model = changed(two_stage(), "isolators", 3, "orientation",
                    value={"axes": {"p": [0.0, 1.0, 1.0], "q": [0.0, 1.0, 0.0]}})
    expect_error(tmp_path, model, f"{I4}.orientation.axes", "p and q must be perpendicular")


# ---------------------------------------------------------------------------
# Names and connections
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("base", [single_stage, two_stage])
@pytest.mark.parametrize("key, value, suggestion", [
    ("body_a", "machin", "machine"),
    ("body_b", "grond", "ground"),
    ("body_b", "mashine", "machine"),
])
def test_unknown_body_suggests_nearest(tmp_path, base, key, value, suggestion) -> None:
    expect_error(tmp_path, changed(base(), "isolators", 3, key, value=value), f"{I4}.{key}",
                 f'unknown body "{value}" \\(did you mean "{suggestion}"\\?\\); '
                 "bodies are: machine, or ground$")


def test_duplicate_body_name(tmp_path: Path) -> None:
    model = single_stage()
    model["bodies"].append({"name": "machine", "mass": 5.0, "inertia": [1.0, 1.0, 1.0]})
    expect_error(tmp_path, model, 'bodies[1] "machine".name',
                 re.escape('duplicate name "machine" (also bodies[0])'))


@pytest.mark.parametrize("base", [single_stage, two_stage])
def test_duplicate_isolator_name(tmp_path, base) -> None:
    expect_error(tmp_path, changed(base(), "isolators", 3, "name", value="I2"),
                 'isolators[3] "I2".name', re.escape('duplicate name "I2" (also isolators[1])'))


@pytest.mark.parametrize("name, message", [
    ("ground", '"ground" is reserved for the rigid foundation$'),
    ("", "a body name must be a non-empty string, got ''$"),
], ids=["ground", "empty"])
def test_body_name_reserved_or_empty(tmp_path, name, message) -> None:
    model = single_stage()
    model["bodies"].append({"name": name, "mass": 5.0, "inertia": [1.0, 1.0, 1.0]})
    expect_error(tmp_path, model, f'bodies[1] "{name}".name', message)


@pytest.mark.parametrize("name, message", [
    ("ground", '"ground" is reserved for the rigid foundation$'),
    ("", "a body name must be a non-empty string, got ''$"),
], ids=["ground", "empty"])
def test_renamed_body_reports_its_name_first(tmp_path, name, message) -> None:
    """Renaming the mounted body leaves the isolators pointing at "machine"; the first
    mistake in the file is the body's name, and that is the one reported."""
    model = changed(single_stage(), "bodies", 0, "name", value=name)
    expect_error(tmp_path, model, f'bodies[0] "{name}".name', message)


def test_name_clash_with_an_intermediate_mass(tmp_path: Path) -> None:
    """A two-stage isolator I4 adds the body I4.mass; the clash is reported where it is written."""
    model = two_stage()
    model["bodies"].append({"name": "I4.mass", "mass": 5.0, "inertia": [1.0, 1.0, 1.0]})
    expect_error(tmp_path, model, f"{I4}.name",
                 re.escape('a two-stage isolator adds the name "I4.mass", which bodies[1] '
                           "already has"))


@pytest.mark.parametrize("base", [single_stage, two_stage])
def test_isolator_joining_a_body_to_itself(tmp_path, base) -> None:
    expect_error(tmp_path, changed(base(), "isolators", 3, "body_b", value="machine"),
                 f"{I4}.body_b", 'joins body "machine" to itself$')


@pytest.mark.parametrize("base", [single_stage, two_stage])
def test_body_a_may_not_be_ground(tmp_path, base) -> None:
    expect_error(tmp_path, changed(base(), "isolators", 3, "body_a", value="ground"),
                 f"{I4}.body_a", "must be a body; the ground goes on body_b$")


@pytest.mark.parametrize("key, value", [
    ("lower_stiffness", STIFFNESS),
    ("lower_loss_factor", 0.1),
    ("lower_damping", [0.0] * 6),
])
def test_lower_keys_need_an_intermediate_mass(tmp_path, key, value) -> None:
    expect_error(tmp_path, changed(single_stage(), "isolators", 3, key, value=value),
                 f"{I4}.{key}", re.escape("only a two-stage isolator (one with an intermediate "
                                          "mass) has a lower spring"))


def test_empty_bodies_list(tmp_path: Path) -> None:
    expect_error(tmp_path, {"name": "nothing", "bodies": [], "isolators": []}, "bodies",
                 "needs at least 1 entry, got 0$")


def test_first_mistake_only_and_nothing_built(tmp_path: Path) -> None:
    """Two mistakes: the first in file order is reported, once, and nothing is returned."""
    model = changed(single_stage(), "bodies", 0, "mass", value=-1.0)
    model = changed(model, "isolators", 3, "stiffness", value=STIFFNESS[:5])
    err = expect_error(tmp_path, model, f"{BODY}.mass", "must be > 0, got -1$")
    assert (err.element, err.key) == (BODY, "mass")
    assert "stiffness" not in str(err)


# ---------------------------------------------------------------------------
# Analysis requests
# ---------------------------------------------------------------------------

@pytest.fixture()
def machine() -> vibiso.System:
    return vibiso.load(single_stage())


@pytest.fixture()
def with_loose_body() -> vibiso.System:
    """The machine on its mounts plus a body that no isolator holds."""
    model = single_stage()
    model["bodies"].append({"name": "loose", "mass": 50.0, "inertia": [2.0, 3.0, 4.0],
                            "cog": [3.0, 0.0, 0.0]})
    return vibiso.load(model)


def test_frf_unknown_input_suggests_nearest(machine: vibiso.System) -> None:
    with pytest.raises(AnalysisError,
                       match=r'unknown input "machine\.Fq" \(did you mean "machine\.F[xyz]"\?\)'):
        vibiso.frf(machine, [1.0, 10.0], inputs=["machine.Fq"], outputs=["machine.z"])


def test_frf_unknown_input_body_suggests_nearest(machine: vibiso.System) -> None:
    with pytest.raises(AnalysisError,
                       match=r'unknown input "machin\.Fz" \(did you mean "machine\.Fz"\?\)'):
        vibiso.frf(machine, [1.0], inputs=["machin.Fz"], outputs=["machine.z"])


def test_frf_unknown_output_suggests_nearest(machine: vibiso.System) -> None:
    with pytest.raises(AnalysisError,
                       match=r'unknown output "machine\.zz" \(did you mean "machine\.z"\?\)'):
        vibiso.frf(machine, [1.0], inputs=["machine.Fz"], outputs=["machine.zz"])


def test_analysis_errors_are_value_errors(machine: vibiso.System) -> None:
    with pytest.raises(ValueError):
        vibiso.frf(machine, [1.0], inputs=["machine.Fz"], outputs=["ground.z"])


@pytest.mark.parametrize("frequencies", [[0.0], [0.0, 1.0, 10.0]])
def test_frf_at_0_hz_without_elastic_path_to_ground(with_loose_body, frequencies) -> None:
    with pytest.raises(AnalysisError, match="the response at 0 Hz is undefined: the model has "
                                            "rigid-body modes"):
        vibiso.frf(with_loose_body, frequencies, inputs=["machine.Fz"], outputs=["machine.z"])


def test_frf_away_from_0_hz_without_elastic_path_is_finite(with_loose_body) -> None:
    values = vibiso.frf(with_loose_body, [1.0, 10.0], inputs=["machine.Fz"],
                                 outputs=["machine.z"]).values
    assert np.all(np.isfinite(values))


def test_modes_without_elastic_path_warn_and_return_zero_modes(with_loose_body) -> None:
    with pytest.warns(RigidBodyModeWarning, match=r"6 rigid-body \(zero-frequency\) mode"):
        modes = vibiso.solve_modes(with_loose_body)
    assert len(modes) == 12
    np.testing.assert_array_equal(modes.frequencies_hz[:6], 0.0)
    assert np.all(modes.frequencies_hz[6:] > 0)
    # The zero modes are the loose body's, the others the machine's.
    loose = modes.body_names.index("loose")
    np.testing.assert_allclose(modes.body_energy[loose, :6], 1.0, atol=1e-9)
    np.testing.assert_allclose(modes.body_energy[loose, 6:], 0.0, atol=1e-9)
