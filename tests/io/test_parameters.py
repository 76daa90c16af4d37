"""Parametrised model files (issue 10, item 1): [parameters], expressions, overrides, writing."""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

import vibiso
from vibiso.cli import main
from vibiso.errors import VibisoError
from vibiso.io.expressions import parse_expression

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))

PARAMETRISED = """
name = "two mounts"
[parameters]
k = 1.0e6
h = 0.3
beta = 20.0
m = 120.0

[[bodies]]
name = "machine"
mass = "m"
inertia = ["m * 0.1", "m * 0.2", "2 * m * 0.125"]
cog = [0.0, 0.0, "h / 2"]

[[isolators]]
name = "I1"
body_a = "machine"
point_a = [0.5, 0.25, "-h"]
stiffness = ["k", "k * 0.25", "k*0.25", 0, 0, 0]
loss_factor = "0.05 + 0*k"
orientation = { rotations_deg = [["x", "beta"]] }

[[isolators]]
name = "I2"
body_a = "machine"
point_a = [-0.5, -0.25, "-h"]
stiffness = ["k", "k * 0.25", "k*0.25", 0, 0, 0]
orientation = { rotations_deg = [["x", "-beta"]] }

[[load_cases]]
name = "lift"
loads = { "machine.Fz" = "m * 9.81" }

[[forcing]]
name = "first order"
rpm = "1500 + 0 * m"
input = { "machine.Fz" = "sqrt(m)" }
"""

# The same model with every expression worked out by hand.
BY_HAND = """
name = "two mounts"
[[bodies]]
name = "machine"
mass = 120.0
inertia = [12.0, 24.0, 30.0]
cog = [0.0, 0.0, 0.15]

[[isolators]]
name = "I1"
body_a = "machine"
point_a = [0.5, 0.25, -0.3]
stiffness = [1.0e6, 2.5e5, 2.5e5, 0, 0, 0]
loss_factor = 0.05
orientation = { rotations_deg = [["x", 20.0]] }

[[isolators]]
name = "I2"
body_a = "machine"
point_a = [-0.5, -0.25, -0.3]
stiffness = [1.0e6, 2.5e5, 2.5e5, 0, 0, 0]
orientation = { rotations_deg = [["x", -20.0]] }

[[load_cases]]
name = "lift"
loads = { "machine.Fz" = 1177.2 }

[[forcing]]
name = "first order"
rpm = 1500.0
input = { "machine.Fz" = 10.954451150103322 }
"""


def _write(tmp_path: Path, text: str, name: str = "m.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def assert_same(a, b, where: str = "system") -> None:
    """Two values equal to the last bit: dataclasses field by field, arrays exactly.

    A frequency table's ``source`` (the file it was read from) is compared as the
    file it names: a written model may reach it by another relative path.
    """
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        assert type(a) is type(b), where
        for field in dataclasses.fields(a):
            x, y = getattr(a, field.name), getattr(b, field.name)
            if field.name == "source" and isinstance(x, str) and isinstance(y, str):
                assert Path(x).resolve() == Path(y).resolve(), where
                continue
            assert_same(x, y, f"{where}.{field.name}")
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b), where
        for n, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{where}[{n}]")
    elif isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for key in a:
            assert_same(a[key], b[key], f"{where}.{key}")
    elif isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        np.testing.assert_array_equal(a, b, err_msg=where)
        assert np.asarray(a).dtype == np.asarray(b).dtype, where
    else:
        assert a == b and type(a) is type(b), (where, a, b)


def test_assert_same_can_fail():
    system = vibiso.load(EXAMPLES[0])
    moved = dataclasses.replace(system, name="other")
    with pytest.raises(AssertionError):
        assert_same(system, moved)
    body = dataclasses.replace(system.bodies[0], mass=np.nextafter(system.bodies[0].mass, 1e9))
    with pytest.raises(AssertionError):
        assert_same(system, dataclasses.replace(system, bodies=(body, *system.bodies[1:])))


# -- expressions -----------------------------------------------------------------------------

@pytest.mark.parametrize("text, expected", [
    ("beta", 30.0),
    ("-beta", -30.0),
    ("2*w + 0.1", 2 * 1.5 + 0.1),
    ("k_upper * 0.25", 2.5e5),
    ("(w - 1) ** 2 / 4", 0.0625),
    ("+w", 1.5),
    ("2 ** -1", 0.5),
    ("sqrt(k_upper)", 1000.0),
    ("sin(radians(beta))", 0.5),
    ("cos(radians(60))", 0.5),
    ("tan(radians(45))", 1.0),
    ("degrees(3.141592653589793)", 180.0),
    ("1e3", 1000.0),
])
def test_expression_values(text, expected):
    parameters = {"beta": 30.0, "w": 1.5, "k_upper": 1e6}
    assert parse_expression(text, parameters).value(parameters) == pytest.approx(expected,
                                                                                  rel=1e-15)


def test_a_parametrised_file_is_the_file_with_the_numbers_written_in(tmp_path):
    assert_same(vibiso.load(_write(tmp_path, PARAMETRISED)),
                vibiso.load(_write(tmp_path, BY_HAND, "hand.toml")))


def test_overrides_are_the_file_with_the_values_edited(tmp_path):
    path = _write(tmp_path, PARAMETRISED)
    edited = _write(tmp_path, PARAMETRISED.replace("k = 1.0e6", "k = 2.0e6")
                    .replace("beta = 20.0", "beta = 35.0"), "edited.toml")
    assert_same(vibiso.load(path, parameters={"k": 2e6, "beta": 35}), vibiso.load(edited))
    model = vibiso.ParametrisedModel.read(path)
    assert model.parameters == {"k": 1e6, "h": 0.3, "beta": 20.0, "m": 120.0}
    assert model.file == str(path)
    assert_same(model.system({"k": 2e6, "beta": 35}), vibiso.load(edited))
    assert_same(model.system(), vibiso.load(path))   # the object is unchanged by a call
    np.testing.assert_array_equal(vibiso.load(path, parameters={"k": 4e6}).isolators[0]
                                  .stiffness.diagonal()[:3], [4e6, 1e6, 1e6])


def test_strings_that_are_not_numbers_stay_strings(tmp_path):
    """A name equal to a parameter is still a name; labels, kinds and axes are untouched."""
    text = PARAMETRISED.replace('name = "I2"', 'name = "k"').replace(
        "[[load_cases]]", '[[load_cases]]\nacceleration = [0, 0, "h"]')
    system = vibiso.load(_write(tmp_path, text))
    assert [iso.name for iso in system.isolators] == ["I1", "k"]
    assert system.load_cases[0].loads == {"machine.Fz": pytest.approx(1177.2, rel=1e-15)}
    model = vibiso.ParametrisedModel.read(tmp_path / "m.toml")
    keys = {(site.element, site.key) for site in model.sites}
    assert ('isolators[0] "I1"', "orientation.rotations_deg[0][1]") in keys
    assert not any(key.endswith("rotations_deg[0][0]") or key == "name" for _, key in keys)


def test_a_file_without_parameters_reads_a_number_string_as_before(tmp_path):
    path = _write(tmp_path, BY_HAND.replace("mass = 120.0", 'mass = "120.0"'))
    with pytest.raises(vibiso.ModelError, match=r'bodies\[0\] "machine"\.mass: input should be '
                       r"a valid number, got '120.0'"):
        vibiso.load(path)
    with pytest.raises(vibiso.ModelError, match=r'unknown parameter "k"; the file\'s parameters '
                       "are: none"):
        vibiso.load(_write(tmp_path, BY_HAND, "h.toml"), parameters={"k": 1.0})


def test_an_empty_parameters_table_allows_constant_expressions(tmp_path):
    text = BY_HAND.replace("mass = 120.0", 'mass = "100 + 20"') + "\n[parameters]\n"
    assert_same(vibiso.load(_write(tmp_path, text)), vibiso.load(_write(tmp_path, BY_HAND, "h")))


I1 = r'isolators\[0\] "I1"'


@pytest.mark.parametrize("key, value, message", [
    ("point_a = [0.5, 0.25, \"-h\"]", 'point_a = [0.5, 0.25, "-hh"]',
     rf'{I1}\.point_a\[2\]: "-hh": unknown parameter "hh" \(did you mean "h"\?\); the file\'s '
     r"parameters are: k, h, beta, m$"),
    ('stiffness = ["k", "k * 0.25"', 'stiffness = ["k", "k / (h - h)"',
     rf'{I1}\.stiffness\[1\]: "k / \(h - h\)": division by zero \(with k = 1e\+06, h = 0.3\)'),
    ('stiffness = ["k", "k * 0.25"', 'stiffness = ["k", "k ** 400"',
     rf"{I1}\.stiffness\[1\]: \"k \*\* 400\": the result is too large"),
    ('stiffness = ["k", "k * 0.25"', 'stiffness = ["k", "sqrt(-k)"',
     rf"{I1}\.stiffness\[1\]: \"sqrt\(-k\)\": a function outside its domain"),
    ('stiffness = ["k", "k * 0.25"', 'stiffness = ["k", "(-k) ** 0.5"',
     rf"{I1}\.stiffness\[1\]: \"\(-k\) \*\* 0.5\": a negative number to a fractional power"),
    ('stiffness = ["k", "k * 0.25"', 'stiffness = ["k", "k * "',
     rf'{I1}\.stiffness\[1\]: cannot read the expression "k \* " \(invalid syntax\); an '
     r"expression has numbers, parameter names, \+ - \* / \*\*, parentheses and the functions "
     "sqrt, sin"),
    ('stiffness = ["k", "k * 0.25"', 'stiffness = ["k", "__import__(\'os\')"',
     rf'{I1}\.stiffness\[1\]: .*unknown function "__import__"; the functions are: sqrt, sin, '
     "cos, tan, radians, degrees"),
    ('stiffness = ["k", "k * 0.25"', 'stiffness = ["k", "k.real"',
     rf'{I1}\.stiffness\[1\]: "k.real": "k.real" is not allowed'),
    ('stiffness = ["k", "k * 0.25"', 'stiffness = ["k", "k if h else 0"',
     r'is not allowed'),
    ('stiffness = ["k", "k * 0.25"', 'stiffness = ["k", "k // 2"', r'"k // 2" is not allowed'),
    ('stiffness = ["k", "k * 0.25"', 'stiffness = ["k", "\'a\' * 2"', r"'a' is not a number"),
    ('stiffness = ["k", "k * 0.25"', 'stiffness = ["k", "sqrt(k, 2)"',
     r"sqrt\(\) takes one argument"),
    ('stiffness = ["k", "k * 0.25"', 'stiffness = ["k", "sqrt"',
     r'unknown parameter "sqrt" .*\(a function is called: name\(x\)\)'),
    ('mass = "m"', 'mass = "m * 1e300 * 1e300"', r'\.mass: "m \* 1e300 \* 1e300" is not finite'),
    ('mass = "m"', 'mass = "-m"', r'bodies\[0\] "machine".mass: '),  # the usual check of mass
    ('loss_factor = "0.05 + 0*k"', 'loss_factor = "0.05 + x"',
     rf'{I1}\.loss_factor: "0.05 \+ x": unknown parameter "x"'),
    ('{ "machine.Fz" = "m * 9.81" }', '{ "machine.Fz" = "m * g" }',
     r'load_cases\[0\] "lift"\.loads\.machine\.Fz: "m \* g": unknown parameter "g"'),
    ('[["x", "beta"]]', '[["x", "betta"]]',
     rf'{I1}\.orientation\.rotations_deg\[0\]\[1\]: "betta": unknown parameter "betta" '
     r'\(did you mean "beta"\?\)'),
    ("h = 0.3", 'h = "k / 10"',
     r"m\.toml: parameters\.h: expected a number, got 'k / 10'; a parameter is a number \(the "
     r"parameters do not refer to each other"),
    ("h = 0.3", "h = true", r"parameters\.h: expected a number, got True"),
    ("h = 0.3", "h = inf", r"parameters\.h: expected a finite number, got inf"),
    ("h = 0.3", "sqrt = 0.3", r"parameters\.sqrt: 'sqrt' cannot be a parameter's name"),
    ("[parameters]", "parameters = 5\n[unused]", r"parameters: expected a table of name = number"),
    ("[parameters]", "[parameter]", r'unknown key \(did you mean "parameters"\?\)'),
])
def test_mistakes_name_the_file_element_and_key(tmp_path, key, value, message):
    assert key in PARAMETRISED
    path = _write(tmp_path, PARAMETRISED.replace(key, value, 1))
    with pytest.raises(vibiso.ModelError, match=message):
        vibiso.ParametrisedModel.read(path)


def test_an_expression_that_fails_only_for_the_override_is_reported_at_its_place(tmp_path):
    model = vibiso.ParametrisedModel.read(_write(tmp_path, PARAMETRISED.replace(
        '"h / 2"', '"1 / (h - 0.5)"')))
    with pytest.raises(vibiso.ModelError, match=r'm\.toml: bodies\[0\] "machine"\.cog\[2\]: '
                       r'"1 / \(h - 0.5\)": division by zero \(with h = 0.5\)'):
        model.system({"h": 0.5})


@pytest.mark.parametrize("values, message", [
    ({"kk": 1.0}, r'm\.toml: parameters: unknown parameter "kk" \(did you mean "k"\?\); the '
                  r"file's parameters are: k, h, beta, m$"),
    ({"k": "big"}, r"parameters\.k: expected a number, got 'big'"),
    ({"k": float("nan")}, r"parameters\.k: expected a finite number, got nan"),
    ({"k": True}, r"parameters\.k: expected a number, got True"),
])
def test_bad_overrides(tmp_path, values, message):
    path = _write(tmp_path, PARAMETRISED)
    with pytest.raises(vibiso.ModelError, match=message):
        vibiso.load(path, parameters=values)


def test_a_dict_model_with_parameters_and_numpy_values():
    data = tomllib.loads(PARAMETRISED)
    data["isolators"][1]["point_a"] = np.array([-0.5, -0.25, -0.3])
    data["parameters"]["k"] = np.float64(1e6)
    model = vibiso.ParametrisedModel.read(data)
    assert model.file is None and model.parameters["k"] == 1e6
    assert_same(model.system(), vibiso.load(tomllib.loads(BY_HAND)))


# -- the command line --------------------------------------------------------------------------

def _subcommands():
    from vibiso.cli import _parser

    parser = _parser()
    action = next(a for a in parser._actions if a.dest == "command")
    return action.choices


#: Subcommands that read no model file (`vibiso srs` reads a shock record).
NO_MODEL = {"srs"}


def test_every_subcommand_takes_set():
    """Every subcommand that reads a model file takes --set (through add_model_argument)."""
    for name, sub in _subcommands().items():
        options = {s for a in sub._actions for s in a.option_strings}
        assert ("--set" in options) == (name not in NO_MODEL), name


def test_set_on_the_command_line_is_the_file_edited(tmp_path, capsys):
    import json

    path = _write(tmp_path, PARAMETRISED)
    edited = _write(tmp_path, PARAMETRISED.replace("k = 1.0e6", "k = 3e6")
                    .replace("h = 0.3", "h = 0.25"), "edited.toml")
    assert main(["modes", str(path), "--set", "k=3e6", "--set", "h = 0.25", "--json"]) == 0
    with_set = json.loads(capsys.readouterr().out)
    assert main(["modes", str(edited), "--json"]) == 0
    assert with_set == json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("option, message", [
    ("k", r'--set: expected NAME=VALUE \(e.g. --set beta=30\), got "k"'),
    ("=3", r'--set: expected NAME=VALUE'),
    ("k=abc", r'--set k: expected a number, got "abc"'),
    ("k=inf", r'--set k: expected a finite number, got "inf"'),
    ("kk=1", r'parameters: unknown parameter "kk" \(did you mean "k"\?\)'),
])
def test_bad_set_options(tmp_path, capsys, option, message):
    from vibiso.cli.common import parameter_values

    path = _write(tmp_path, PARAMETRISED)
    assert main(["modes", str(path), "--set", option]) == 1
    assert "vibiso: error: " in capsys.readouterr().err
    with pytest.raises(VibisoError, match=message):
        vibiso.load(path, parameters=parameter_values([option]))


# -- writing -----------------------------------------------------------------------------------

@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_examples_round_trip_to_the_last_bit(tmp_path, example):
    model = vibiso.ParametrisedModel.read(example)
    written = model.write(tmp_path / "copy.toml")
    assert_same(vibiso.load(written), vibiso.load(example))


def test_a_parametrised_model_written_out_has_its_numbers_filled_in(tmp_path):
    model = vibiso.ParametrisedModel.read(_write(tmp_path, PARAMETRISED))
    values = {"k": 1.7e6, "beta": 12.5, "h": 1 / 3}
    written = model.write(tmp_path / "best.toml", values)
    text = written.read_text(encoding="utf-8")
    data = tomllib.loads(text)
    assert "parameters" not in data
    assert text.startswith("# Written by vibiso from ")
    assert ("# with parameters: k = 1700000.0, h = 0.3333333333333333, beta = 12.5, m = 120.0"
            in text)
    assert data["isolators"][1]["orientation"]["rotations_deg"] == [["x", -12.5]]
    assert data["bodies"][0]["cog"][2] == (1 / 3) / 2
    assert_same(vibiso.load(written), model.system(values))
    assert_same(vibiso.load(model.filled(values)), model.system(values))
    kept = vibiso.ParametrisedModel.read(model.write(tmp_path / "kept.toml", values,
                                                     keep_expressions=True))
    assert kept.parameters == {**model.parameters, **values}
    assert len(kept.sites) == len(model.sites)
    assert_same(kept.system(), model.system(values))


def test_file_references_resolve_from_the_written_file(tmp_path):
    from tests.analysis.foundation.test_coupling import LABELS, _matrix, _write_csv

    source = tmp_path / "project"
    (source / "tables").mkdir(parents=True)
    (source / "tables" / "mount.csv").write_text(
        "frequency_hz, ratio_p, stiffness_q, loss_factor\n"
        "5, 1.0, 4e6, 0.05\n20, 1.4, 6e6, 0.08\n80, 2.0, 8e6, 0.12\n")
    freq = np.array([10.0, 20.0, 40.0])
    _write_csv(source / "deck.csv", freq, _matrix(freq), LABELS)
    text = (ROOT / "examples" / "paper_single_stage.toml").read_text()
    text = text.replace(
        "stiffness = [1.0e7, 2.0e6", 'stiffness = ["k", 2.0e6', 1)
    text = text.replace('orientation = { rotations_deg = [["x", 30.0]] }',
                        'orientation = { rotations_deg = [["x", 30.0]] }\n'
                        'frequency_table = { file = "tables/mount.csv" }', 1)
    text += ('\n[parameters]\nk = 1e7\n'
             '[foundation]\ntype = "csv"\nfile = "deck.csv"\nkind = "mobility"\n'
             'positions = { I1 = [1.0, 0.5, "-0.95"], I2 = [1.0, -0.5, -0.95] }\n')
    path = _write(source, text)
    model = vibiso.ParametrisedModel.read(path)
    assert model.system().isolators[0].table is not None
    for target in (tmp_path / "elsewhere" / "deeper", source, tmp_path):
        target.mkdir(parents=True, exist_ok=True)
        written = model.write(target / "best.toml", {"k": 2e7})
        assert_same(vibiso.load(written), model.system({"k": 2e7}))
        a, b = vibiso.io.load_foundation(written), vibiso.io.load_foundation(path)
        np.testing.assert_array_equal(a.receptance, b.receptance)
        np.testing.assert_array_equal(a.positions, b.positions)
    assert tomllib.loads((source / "best.toml").read_text())["foundation"]["file"] == "deck.csv"


def test_load_foundation_evaluates_expressions(tmp_path):
    from vibiso.analysis.foundation import receptance_at
    from vibiso.io import load_foundation

    text = PARAMETRISED + ('\n[foundation]\ntype = "springs"\nstiffness = ["k * 100", '
                           '"k * 100", "k * 100"]\n')
    hand = BY_HAND + '\n[foundation]\ntype = "springs"\nstiffness = [1e8, 1e8, 1e8]\n'
    freq = np.array([5.0, 50.0])
    np.testing.assert_array_equal(receptance_at(load_foundation(_write(tmp_path, text)), freq),
                                  receptance_at(load_foundation(_write(tmp_path, hand, "h.toml")),
                                                freq))


# -- derivatives of expressions (for the sensitivities) ------------------------------------------

@pytest.mark.parametrize("text", ["beta", "-beta", "2*w + 0.1", "w * beta / (1 + w) ** 2",
                                  "sqrt(w * beta)", "sin(radians(beta)) * cos(w)",
                                  "tan(w / 3) - degrees(w)", "w ** beta / 1e10", "2 ** w",
                                  "1 / w - beta / w", "0.5 * (w - beta)"])
def test_expression_gradient_is_the_central_difference(text):
    values = {"w": 1.3, "beta": 7.0}
    expression = parse_expression(text, values)
    value, gradient = expression.gradient(values, ["beta", "w"])
    assert value == pytest.approx(expression.value(values), rel=1e-15)
    for n, name in enumerate(["beta", "w"]):
        h = 1e-5 * max(1.0, abs(values[name]))
        up = expression.value({**values, name: values[name] + h})
        down = expression.value({**values, name: values[name] - h})
        scale = max(abs(gradient[n]), abs(value), 1.0)
        assert gradient[n] == pytest.approx((up - down) / (2 * h), abs=1e-7 * scale), name


def test_expression_gradient_of_a_constant_is_zero():
    value, gradient = parse_expression("3 * 2", {"w": 1.0}).gradient({"w": 1.0}, ["w"])
    assert value == 6.0 and gradient.tolist() == [0.0]
    assert math.isclose(parse_expression("w", {"w": 2.0}).gradient({"w": 2.0}, ["w"])[1][0], 1.0)


def test_the_model_keeps_its_own_copy_of_a_dict():
    data = tomllib.loads(PARAMETRISED)
    data["isolators"][0]["point_a"] = np.array([0.5, 0.25, -0.3])
    model = vibiso.ParametrisedModel.read(data)
    before = model.system()
    data["parameters"]["k"] = 5e6
    data["bodies"][0]["cog"][2] = "h"
    data["isolators"][0]["point_a"][0] = 9.0
    assert_same(model.system(), before)
