"""Analytic sensitivities (issue 10, item 3) against central finite differences.

Every derivative is compared with a fourth-order central difference of vibiso's own
analyses (modes, kinetic energy, transmitted forces, static loads) run on the model
rebuilt at shifted parameter values: ``(8 (f(p+h) - f(p-h)) - (f(p+2h) - f(p-2h))) / 12h``
with ``h = 1e-4 |p|``, whose truncation error (``h^4``) and rounding error
(``eps / h``) are both far below the tolerance.  The tolerance is 1e-6 relative to
the largest derivative of the compared array (the derivative's scale).
"""

from __future__ import annotations

import tomllib
import warnings

import numpy as np
import pytest

import vibiso
from vibiso.errors import AnalysisError, RepeatedModeWarning

# A machine on a raft on the ground: every parameter kind the sensitivities follow.
# k, kr: stiffness (diagonal and a 6x6 entry, shared by several mounts); beta, gam:
# angles (rotations_deg, axes p through sin/cos, a two-stage isolator's turn); x0, h,
# px: positions (point_a, point_b, an elastic centre, a two-stage isolator); m, ixx:
# mass and inertia (with products of inertia); mi: an intermediate mass and inertia;
# cz: a CoG (a body's and an intermediate mass's); eta: loss factor; c: viscous
# damping; g: a load case's acceleration.  h also scales a load case's moment.
RICH = """[parameters]
k = 2.0e6
kr = 3.0e4
beta = 25.0
gam = 10.0
x0 = 0.6
h = 0.35
m = 800.0
ixx = 90.0
cz = 0.12
eta = 0.08
c = 300.0
px = 0.3
mi = 20.0
g = 9.81

[[bodies]]
name = "machine"
mass = "m"
inertia = ["ixx", 140.0, 160.0, 5.0, "-2.0 + 0*ixx", 3.0]
cog = [0.05, -0.02, "cz"]

[[bodies]]
name = "raft"
mass = 500.0
inertia = [[60.0, 1.0, 0.0], [1.0, 90.0, 0.0], [0.0, 0.0, 120.0]]
cog = [0.0, 0.0, -0.5]

[[isolators]]
name = "I1"
body_a = "machine"
point_a = ["x0", 0.4, "-h"]
body_b = "raft"
point_b = ["x0", 0.4, -0.45]
stiffness = ["k", "0.3*k", "0.4*k", "kr", "kr", "2*kr"]
loss_factor = "eta"
damping = ["c", "c", "c", 0, 0, 0]
orientation = { rotations_deg = [["x", "beta"], ["z", "gam"]] }

[[isolators]]
name = "I2"
body_a = "machine"
point_a = ["-x0", 0.4, "-h"]
body_b = "raft"
stiffness = ["k", "0.3*k", "0.4*k", "kr", "kr", "2*kr"]
loss_factor = "eta"
orientation = { rotations_deg = [["x", "-beta"]] }

[[isolators]]
name = "I3"
body_a = "machine"
point_a = ["x0", -0.4, "-h"]
body_b = "raft"
stiffness = ["k", "0.3*k", "0.4*k", "kr", "kr", "2*kr"]
formulation = "bushing"
elastic_centre = ["x0", -0.4, "-h - 0.02"]
[isolators.orientation.axes]
p = [0.0, "sin(radians(beta))", "cos(radians(beta))"]
q = [1.0, 0.0, 0.0]

[[isolators]]
name = "I4"
body_a = "machine"
point_a = ["-x0", -0.4, "-h"]
point_b = ["-x0", -0.4, -0.47]
body_b = "raft"
stiffness = ["k", "0.3*k", "0.4*k", "kr", "kr", "2*kr"]
orientation = { matrix = [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]] }

[[isolators]]
name = "R1"
body_a = "raft"
point_a = ["px", 0.5, -0.6]
stiffness = [4e6, 2e6, 2e6, 1e4, 1e4, 1e4]
loss_factor = 0.05
intermediate = { mass = "mi", inertia = [0.4, 0.5, "mi * 0.03"] }
lower_stiffness = ["2*k", 2e6, 2e6, 1e4, 1e4, 1e4]
orientation = { rotations_deg = [["y", "gam"]] }

[[isolators]]
name = "R2"
body_a = "raft"
point_a = [-0.5, 0.5, -0.6]
stiffness = [4e6, 2e6, 2e6, 1e4, 1e4, 1e4]
loss_factor = 0.05

[[isolators]]
name = "R3"
body_a = "raft"
point_a = [0.5, -0.5, -0.6]
point_b = [0.5, -0.5, -0.62]
stiffness = [4e6, 2e6, 2e6, 1e4, 1e4, 1e4]
loss_factor = 0.05

[[isolators]]
name = "R4"
body_a = "raft"
point_a = [-0.5, -0.5, -0.6]
stiffness = [[4e6, 1e5, 0, 0, 0, 0], [1e5, "k", 0, 0, 0, 0], [0, 0, 2e6, 0, 0, 0],
             [0, 0, 0, 1e4, 0, 0], [0, 0, 0, 0, 1e4, 0], [0, 0, 0, 0, 0, 1e4]]
loss_factor = 0.05
intermediate = { mass = 15.0, inertia = [0.3, 0.3, 0.3], cog = ["-0.5", -0.5, "-0.6 - cz"] }

[[load_cases]]
name = "lateral"
acceleration = [0.0, "0.5*g", 0.0]
loads = { "machine.Mx" = "300 * h" }
gravity = true
"""

# A block on four equal mounts at the corners of a square: its x and y motions are
# repeated modes.  k scales three mounts, k1 the fourth (breaking the symmetry);
# a (the half-spacing) and m (the mass) keep it.
SYMMETRIC = """[parameters]
k = 1.0e6
k1 = 1.0e6
a = 0.5
m = 400.0

[[bodies]]
name = "block"
mass = "m"
inertia = [50.0, 50.0, 70.0]

[[isolators]]
name = "I1"
body_a = "block"
point_a = ["a", "a", -0.3]
stiffness = ["k1", "0.5*k1", "0.5*k1", 0, 0, 0]
[[isolators]]
name = "I2"
body_a = "block"
point_a = ["-a", "a", -0.3]
stiffness = ["k", "0.5*k", "0.5*k", 0, 0, 0]
[[isolators]]
name = "I3"
body_a = "block"
point_a = ["a", "-a", -0.3]
stiffness = ["k", "0.5*k", "0.5*k", 0, 0, 0]
[[isolators]]
name = "I4"
body_a = "block"
point_a = ["-a", "-a", -0.3]
stiffness = ["k", "0.5*k", "0.5*k", 0, 0, 0]
"""

FREQ = [3.0, 10.0, 40.0]
INPUTS = {"machine.Fz": 1.0, "machine.My": 0.3j}


def _quantities(system: vibiso.System) -> dict[str, np.ndarray]:
    modes = vibiso.solve_modes(system)
    static = vibiso.solve_static(system)
    return {
        "natural_hz": modes.frequencies_hz,
        "kinetic_energy": modes.kinetic_energy,
        "transmitted": vibiso.transmitted_forces(system, FREQ, INPUTS, method="direct").values,
        "static_forces": np.array([[i.forces for i in r.isolators] for r in static]),
        "static_deflections": np.array([[i.deflection for i in r.isolators] for r in static]),
        "static_displacements": np.array([r.displacements for r in static]),
    }


def _central(model, name, quantity=_quantities, values=None, relative=1e-4):
    """The fourth-order central difference of every quantity with respect to ``name``,
    as ``{key: (derivative, noise)}``, ``noise`` the difference's rounding error
    ``eps |f| / h``, below which nothing can be compared."""
    base = {**model.parameters, **(values or {})}
    p = base[name]
    h = relative * abs(p)
    at = {s: quantity(model.system({**base, name: p + s * h})) for s in (-2, -1, 1, 2)}
    return {key: ((8 * (at[1][key] - at[-1][key]) - (at[2][key] - at[-2][key])) / (12 * h),
                  100 * np.finfo(float).eps * np.abs(at[1][key]).max() / h)
            for key in at[1]}


def assert_derivative(analytic, reference, what):
    """``analytic`` within 1e-6 of ``reference`` relative to the derivative's scale
    (``reference`` is a ``(derivative, noise)`` pair from :func:`_central`)."""
    reference, noise = reference
    analytic, reference = np.asarray(analytic), np.asarray(reference)
    assert analytic.shape == reference.shape, what
    scale = max(np.abs(reference).max(initial=0.0), np.abs(analytic).max(initial=0.0))
    error = np.abs(analytic - reference).max(initial=0.0)
    assert error <= max(1e-6 * scale, noise), f"{what}: error {error:.3g} of scale {scale:.3g}"


@pytest.fixture(scope="module")
def rich():
    model = vibiso.ParametrisedModel.read(tomllib.loads(RICH))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = vibiso.sensitivities(model, frequencies_hz=FREQ, inputs=INPUTS)
    return model, result


RICH_PARAMETERS = list(tomllib.loads(RICH)["parameters"])


@pytest.mark.parametrize("name", RICH_PARAMETERS)
def test_every_parameter_kind_agrees_with_central_differences(rich, name):
    model, result = rich
    j = result.index(name)
    reference = _central(model, name)
    for key, value in reference.items():
        assert_derivative(getattr(result, f"d_{key}")[..., j], value, f"{name}: d_{key}")


def test_values_are_the_analyses_values(rich):
    model, result = rich
    for key, value in _quantities(model.system()).items():  # not derivatives: values
        np.testing.assert_allclose(getattr(result, key), value, rtol=1e-12, atol=1e-12 * np.abs(
            value).max(), err_msg=key)
    assert result.parameters == tuple(RICH_PARAMETERS)
    assert result.static_cases == ("gravity", "lateral")
    assert result.grounded == ("R1.lower", "R2", "R3", "R4.lower")
    assert result.d_transmitted.shape == (3, 4, 6, len(RICH_PARAMETERS))
    assert result.d_kinetic_energy.shape == (result.kinetic_energy.shape + (len(RICH_PARAMETERS),))


def test_parameters_that_do_not_enter_have_zero_derivatives(rich):
    """Loss factor and damping leave the undamped modes and the statics alone; gravity the
    modes; the analytic zeros are exact."""
    _, result = rich
    for name in ("eta", "c"):
        j = result.index(name)
        for key in ("d_natural_hz", "d_kinetic_energy", "d_static_forces"):
            assert not np.any(getattr(result, key)[..., j]), (name, key)
        assert np.any(result.d_transmitted[..., j])
    assert not np.any(result.d_natural_hz[..., result.index("g")])


def test_magnitude_derivative(rich):
    model, result = rich
    j = result.index("k")

    def magnitude(system):
        return {"m": np.abs(vibiso.transmitted_forces(system, FREQ, INPUTS,
                                                      method="direct").values)}

    reference = _central(model, "k", magnitude)["m"]
    assert_derivative(result.d_transmitted_magnitude[..., j], reference, "d|T|/dk")


def test_a_subset_of_parameters_at_other_values(rich):
    model, _ = rich
    values = {"beta": 12.0, "k": 3.1e6}
    result = vibiso.sensitivities(model, ["beta", "x0"], values=values)
    assert result.parameters == ("beta", "x0") and result.values["beta"] == 12.0
    assert result.frequencies_hz.shape == (0,) and result.d_transmitted.shape[-1] == 2
    for j, name in enumerate(result.parameters):
        reference = _central(model, name, values=values)
        assert_derivative(result.d_natural_hz[:, j], reference["natural_hz"], name)
        assert_derivative(result.d_static_forces[..., j], reference["static_forces"], name)


def _random_model(seed: int) -> str:
    """A machine on 3 to 6 randomly placed, oriented and sized mounts; one parameter
    of each kind, used at random places (through random expressions)."""
    rng = np.random.default_rng(seed)
    mass = rng.uniform(50, 2000)
    dims = rng.uniform(0.3, 2.0, 3)
    inertia = mass * (dims.sum() ** 2 - dims ** 2) / 12 * rng.uniform(0.5, 1.0)
    n = int(rng.integers(3, 7))

    def r(value):
        return repr(float(value))

    lines = ["[parameters]", f"s = {r(rng.uniform(0.5, 2.0))}", f"x = {r(rng.uniform(0.1, 0.5))}",
             f"t = {r(rng.uniform(5, 40))}", f"mm = {r(mass)}", f"j = {r(inertia[0])}",
             f"zc = {r(rng.uniform(0.05, 0.3))}", "",
             "[[bodies]]", 'name = "machine"', 'mass = "mm"',
             f'inertia = ["j", {r(inertia[1])}, {r(inertia[2])}]',
             f'cog = [{r(rng.uniform(-0.1, 0.1))}, {r(rng.uniform(-0.1, 0.1))}, "zc"]']
    for i in range(n):
        angle = 2 * np.pi * i / n + rng.uniform(-0.3, 0.3)
        radius = rng.uniform(0.3, 1.0)
        k = rng.uniform(1e5, 1e7)
        stiffness = [k, k * rng.uniform(0.1, 1), k * rng.uniform(0.1, 1)] + list(
            k * rng.uniform(1e-4, 1e-2, 3))
        entries = [r(v) for v in stiffness]
        for which in rng.choice(6, size=2, replace=False):
            entries[which] = f'"{r(stiffness[which])} * s"'
        point = [r(radius * np.cos(angle)), r(radius * np.sin(angle)), r(-rng.uniform(0.1, 0.5))]
        which = int(rng.integers(3))
        point[which] = f'"{point[which]} + x * {r(rng.uniform(-1, 1))}"'
        axes = rng.choice(["x", "y", "z"], size=2)
        steps = [f'["{axes[0]}", "t * {r(rng.uniform(-1.5, 1.5))}"]',
                 f'["{axes[1]}", {r(rng.uniform(-60, 60))}]']
        lines += ["", "[[isolators]]", f'name = "I{i + 1}"', 'body_a = "machine"',
                  f"point_a = [{', '.join(point)}]", f"stiffness = [{', '.join(entries)}]",
                  f"loss_factor = {r(rng.uniform(0, 0.2))}",
                  f"orientation = {{ rotations_deg = [{', '.join(steps)}] }}"]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("seed", range(6))
def test_random_models_agree_with_central_differences(seed):
    model = vibiso.ParametrisedModel.read(tomllib.loads(_random_model(seed)))
    inputs = {"machine.Fx": 0.5, "machine.Fz": 1.0, "machine.Mz": 0.2}
    system = model.system()
    top = vibiso.solve_modes(system).frequencies_hz[-1]
    freq = [0.3 * top, 1.7 * top]

    def quantities(system):
        modes, static = vibiso.solve_modes(system), vibiso.solve_static(system)[0]
        return {"natural_hz": modes.frequencies_hz, "kinetic_energy": modes.kinetic_energy,
                "transmitted": vibiso.transmitted_forces(system, freq, inputs,
                                                         method="direct").values,
                "static_forces": np.array([i.forces for i in static.isolators]),
                "static_deflections": np.array([i.deflection for i in static.isolators])}

    result = vibiso.sensitivities(model, frequencies_hz=freq, inputs=inputs)
    for j, name in enumerate(result.parameters):
        reference = _central(model, name, quantities)
        for key, value in reference.items():
            analytic = getattr(result, f"d_{key}")[..., j]
            if key.startswith("static"):
                analytic = analytic[0]
            assert_derivative(analytic, value, f"seed {seed}, {name}: d_{key}")


# -- repeated modes --------------------------------------------------------------------------

@pytest.fixture(scope="module")
def symmetric():
    model = vibiso.ParametrisedModel.read(tomllib.loads(SYMMETRIC))
    with pytest.warns(RepeatedModeWarning, match=r"repeated modes \(1, 2; 5, 6, within 1e-06"):
        result = vibiso.sensitivities(model, static=False)
    return model, result


def _eigenvalues(system):
    return {"lambda": (2 * np.pi * vibiso.solve_modes(system).frequencies_hz) ** 2}


def test_repeated_modes_are_found(symmetric):
    _, result = symmetric
    assert result.repeated == ((1, 2), (5, 6))
    np.testing.assert_allclose(result.natural_hz[0], result.natural_hz[1], rtol=1e-12)
    assert np.all(np.isnan(result.d_shapes[:, [0, 1, 4, 5]]))
    assert np.all(np.isnan(result.d_kinetic_energy[:, [0, 1, 4, 5]]))
    assert np.all(np.isfinite(result.d_shapes[:, [2, 3]]))


@pytest.mark.parametrize("name", ["a", "m"])
def test_a_parameter_that_keeps_the_symmetry_has_the_central_difference(symmetric, name):
    model, result = symmetric
    j = result.index(name)
    reference = _central(model, name, _eigenvalues)["lambda"]
    assert_derivative(result.d_eigenvalues[:, j], reference, name)
    simple = [2, 3]
    energy, noise = _central(model, name,
                             lambda s: {"e": vibiso.solve_modes(s).kinetic_energy})["e"]
    assert_derivative(result.d_kinetic_energy[:, simple, j], (energy[:, simple], noise), name)


@pytest.mark.parametrize("name", ["k", "k1"])
def test_a_parameter_that_splits_a_group_has_its_one_sided_derivatives(symmetric, name):
    """The group's derivatives are the eigenvalues of phi_c^T (dK - lambda dM) phi_c,
    ascending: the forward difference's order; the backward difference sees them reversed."""
    model, result = symmetric
    j = result.index(name)
    p = model.parameters[name]
    h = 1e-7 * p
    lam = {s: _eigenvalues(model.system({name: p + s * h}))["lambda"] for s in (-1, 0, 1)}
    forward, backward = (lam[1] - lam[0]) / h, (lam[0] - lam[-1]) / h
    analytic = result.d_eigenvalues[:, j]
    scale = np.abs(analytic).max()
    assert np.abs(forward - analytic).max() <= 1e-5 * scale
    reversed_groups = analytic.copy()
    reversed_groups[[0, 1]], reversed_groups[[4, 5]] = analytic[[1, 0]], analytic[[5, 4]]
    assert np.abs(backward - reversed_groups).max() <= 1e-5 * scale
    assert abs(analytic[5] - analytic[4]) > 1e-3 * scale   # the group does split


def test_the_group_derivatives_are_the_projected_eigenvalues(symmetric):
    """An independent statement of the rule: assemble K at p +- h by vibiso and project."""
    model, result = symmetric
    j = result.index("k1")
    p = model.parameters["k1"]
    h = 1e-3 * p
    base = model.system()
    modes = vibiso.solve_modes(base)
    group = modes.shapes[:, [4, 5]]
    dk = (vibiso.assemble(model.system({"k1": p + h})).stiffness
          - vibiso.assemble(model.system({"k1": p - h})).stiffness) / (2 * h)  # K is linear in k1
    expected = np.linalg.eigvalsh(group.T @ dk @ group)
    np.testing.assert_allclose(result.d_eigenvalues[[4, 5], j], expected, rtol=1e-7)


# -- bad input -------------------------------------------------------------------------------

def test_bad_input(rich):
    model, _ = rich
    with pytest.raises(AnalysisError, match=r'unknown parameter "bta" \(did you mean "beta"\?\)'):
        vibiso.sensitivities(model, ["bta"])
    with pytest.raises(AnalysisError, match="give frequencies_hz and inputs together"):
        vibiso.sensitivities(model, frequencies_hz=[1.0])
    with pytest.raises(AnalysisError, match="a parameter is named twice"):
        vibiso.sensitivities(model, ["k", "k"])
    with pytest.raises(AnalysisError, match="cluster_tolerance must be"):
        vibiso.sensitivities(model, cluster_tolerance=-1.0)
    with pytest.raises(AnalysisError, match=r'unknown input "machine.Fq"'):
        vibiso.sensitivities(model, frequencies_hz=[1.0], inputs="machine.Fq")
    with pytest.raises(AnalysisError, match=r"index|no parameter \"kk\""):
        vibiso.sensitivities(model, ["k"]).index("kk")
    plain = vibiso.ParametrisedModel.read(vibiso.ParametrisedModel.read(tomllib.loads(RICH))
                                          .filled())
    with pytest.raises(AnalysisError, match=r"no parameters to differentiate: the model file "
                       r"has no \[parameters\] table"):
        vibiso.sensitivities(plain)


def test_a_parameter_in_a_frequency_table_is_refused():
    data = tomllib.loads(SYMMETRIC)
    data["isolators"][0]["frequency_table"] = {"frequency_hz": [1.0, 100.0],
                                               "stiffness_ratio": [1.0, "1 + a"]}
    model = vibiso.ParametrisedModel.read(data)
    with pytest.raises(AnalysisError, match=r'isolators\[0\] "I1"\.frequency_table\.'
                       r"stiffness_ratio\[1\]: the sensitivities do not follow"):
        vibiso.sensitivities(model, ["a"], static=False)


def test_a_free_model_has_no_static_sensitivities_unless_asked_without():
    data = tomllib.loads(SYMMETRIC)
    for iso in data["isolators"]:
        iso["stiffness"][2] = 0.0
    model = vibiso.ParametrisedModel.read(data)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(AnalysisError, match="no static equilibrium"):
            vibiso.sensitivities(model)
        result = vibiso.sensitivities(model, static=False)
    assert result.static_cases == () and result.d_static_forces.shape == (0, 4, 6, 4)
    assert np.all(np.isnan(result.d_natural_hz[: 1]))   # a rigid-body mode


# -- the docs' example -----------------------------------------------------------------------

def test_docs_example_runs_and_says_what_it_shows(monkeypatch):
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    monkeypatch.chdir(root)
    text = (root / "docs" / "sensitivities.md").read_text()
    (block,) = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    namespace: dict = {}
    exec(compile(block, "docs/sensitivities.md", "exec"), namespace)
    s, relative = namespace["s"], namespace["relative"]
    model = namespace["model"]
    reference, _ = _central(model, "beta",
                            lambda system: {"f": vibiso.solve_modes(system).frequencies_hz})["f"]
    np.testing.assert_allclose(s.d_natural_hz[:, s.index("beta")], reference, rtol=1e-6,
                               atol=1e-9)
    flat = " ".join(text.split())
    assert (f"the fourth mode, {s.natural_hz[3]:.2f} Hz, rises by {s.d_natural_hz[3, 1]:.2f} "
            f"Hz per degree of inclination and the third, {s.natural_hz[2]:.2f} Hz, falls by "
            f"{-s.d_natural_hz[2, 1]:.2f} Hz per degree: `relative` is {relative[3, 1]:.2f} and "
            f"{relative[2, 1]:.2f} for them") in flat
    assert s.d_transmitted_magnitude.shape == (1, 6, 6, 2)


def test_the_parametrised_example_is_the_paper_example():
    import dataclasses
    from pathlib import Path

    from tests.io.test_parameters import assert_same

    examples = Path(__file__).resolve().parents[2] / "examples"
    parametrised = vibiso.load(examples / "inclined_mounts.toml")
    paper = vibiso.load(examples / "paper_single_stage.toml")
    assert_same(dataclasses.replace(parametrised, name=paper.name), paper)


def test_frequency_tables_in_the_transmitted_forces():
    """A mount with a frequency table (its stiffness a parameter) and a two-stage isolator
    whose lower spring has one: the table's dynamic stiffness is differentiated."""
    data = tomllib.loads(SYMMETRIC)
    data["isolators"][0]["frequency_table"] = {
        "frequency_hz": [1.0, 20.0, 200.0], "stiffness_ratio": [1.0, 1.3, 2.0],
        "loss_factor": [0.05, 0.1, 0.2]}
    data["isolators"][3]["intermediate"] = {"mass": "m / 20", "inertia": [1.0, 1.0, 1.5]}
    data["isolators"][3]["lower_stiffness"] = ["2 * k", "k", "k", 0, 0, 0]
    data["isolators"][3]["lower_frequency_table"] = {
        "frequency_hz": [1.0, 200.0], "stiffness_ratio": [1.0, 1.5], "loss_factor": [0.1, 0.1]}
    for iso in data["isolators"]:  # rotational stiffness: no repeated modes to warn about
        iso["stiffness"][3:] = [1e3, 2e3, 3e3]
    model = vibiso.ParametrisedModel.read(data)
    freq, inputs = [4.0, 15.0, 60.0], {"block.Fx": 1.0, "block.Fz": 0.5}

    def forces(system):
        return {"t": vibiso.transmitted_forces(system, freq, inputs, method="direct").values}

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RepeatedModeWarning)
        result = vibiso.sensitivities(model, frequencies_hz=freq, inputs=inputs)
    for j, name in enumerate(result.parameters):
        assert_derivative(result.d_transmitted[..., j], _central(model, name, forces)["t"], name)


def test_shape_derivatives_in_chunks_and_the_size_limit(rich, monkeypatch):
    from vibiso.analysis import sensitivity

    model, whole = rich
    monkeypatch.setattr(sensitivity, "CHUNK_ENTRIES", 1)  # one mode per solve
    chunked = vibiso.sensitivities(model, ["beta", "m"], static=False)
    np.testing.assert_allclose(chunked.d_shapes, whole.d_shapes[..., [whole.index("beta"),
                                                                       whole.index("m")]],
                               rtol=1e-12, atol=1e-12 * np.abs(whole.d_shapes).max())
    monkeypatch.setattr(sensitivity, "MAX_DOF", 18)
    with pytest.raises(AnalysisError, match=r"dense matrices, for at most 18 DOFs \(3 bodies\); "
                       "this model has 24"):
        vibiso.sensitivities(model)


def test_closed_forms_of_a_block_on_four_vertical_springs():
    """The bounce mode f = sqrt(4 k / m) / 2 pi: df/dk = f / 2k, df/dm = -f / 2m; the static
    sag d = m g / 4k: dd/dk = -d / k, dd/dm = d / m; each mount's load m g / 4: d/dm = g / 4."""
    data = tomllib.loads(SYMMETRIC)
    data["isolators"][0]["stiffness"] = ["k", "0.5*k", "0.5*k", 0, 0, 0]  # all four equal
    model = vibiso.ParametrisedModel.read(data)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RepeatedModeWarning)
        result = vibiso.sensitivities(model, ["k", "m"])
    k, m, g = model.parameters["k"], model.parameters["m"], 9.81
    bounce = int(np.argmax(result.kinetic_energy[2]))           # the mode that is all z
    f = np.sqrt(4 * k / m) / (2 * np.pi)
    assert result.natural_hz[bounce] == pytest.approx(f, rel=1e-12)
    np.testing.assert_allclose(result.d_natural_hz[bounce], [f / (2 * k), -f / (2 * m)],
                               rtol=1e-10)
    sag = m * g / (4 * k)
    assert result.static_displacements[0, 2] == pytest.approx(-sag, rel=1e-12)
    np.testing.assert_allclose(result.d_static_displacements[0, 2], [sag / k, -sag / m],
                               rtol=1e-10)
    np.testing.assert_allclose(result.d_static_forces[0, :, 0, 1], g / 4, rtol=1e-10)
    np.testing.assert_allclose(result.d_static_forces[0, :, 0, 0], 0.0, atol=1e-15)
