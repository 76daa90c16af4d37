"""Every analysis runs with the System alone, its defaults taken from the model (issue 17).

For every example model (``examples/*.toml`` and the models of ``examples/studies/``)
each public analysis is called with the System and nothing else.  An analysis whose
model table the example lacks (``foundation_response`` without ``[foundation]``) is
skipped with that reason.  Statics and the forcing check are compared with an
independent reading of the model file: ``K u = f`` solved by numpy for the file's
gravity and each of its ``[[load_cases]]``, and the names and frequencies
(``rpm * order / 60`` or ``frequency_hz``) of its ``[[forcing]]`` entries.
"""

import inspect
import tomllib

import numpy as np
import pytest

import vibiso
from tests.conftest import EXAMPLES
from vibiso.analysis.response import default_excitation, default_outputs, model_frequencies

MODELS = sorted(EXAMPLES.glob("*.toml")) + sorted(
    path for path in (EXAMPLES / "studies").glob("*.toml")
    if "bodies" in tomllib.loads(path.read_text(encoding="utf-8")))
LOADS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")

#: The analyses that run with the System alone, each with the model table it needs.
ANALYSES = {
    "solve_modes": None, "assemble": None, "solve_static": None, "check_forcing": None,
    "frf": None, "transmitted_forces": None, "transmitted_summary": None,
    "load_response": None, "acceleration_transmissibility": None,
    "rigid_insertion_loss": None, "effective_mass": None, "strain_energy": None,
    "check_decoupling": None, "elastic_centre": None, "principal_axes": None,
    "frame_energy": None, "purity": None,
    "foundation_response": "foundation", "insertion_loss": "foundation",
    "run_shock_cases": "shock",
}

#: The analyses whose excitation (or question) the model file cannot describe: they keep
#: their required arguments.
REQUIRED = {
    "unbalance_response": "the unbalance (mass, radius, plane) is not a model-file table",
    "order_response": "engine orders are not a model-file table",
    "base_motion_response": "the base motion is not a model-file table",
    "random_response": "the excitation's PSD is not a model-file table",
    "shock_response": "the pulse or record of one run; the model's own [[shock]] cases run "
                      "through run_shock_cases",
    "response_spectrum_check": "design spectra are read from their own CSV file",
    "shock_response_spectrum": "the SRS of a record or pulse, not of a model",
    "sensitivities": "a ParametrisedModel's parameters, not a System",
    "torque_roll_axis": "the torque's axis is the question asked",
    "frame_axes": "the frame asked for is the question asked",
}


def _system_functions():
    """Every public function whose first parameter is the System."""
    for name in sorted(vibiso._LAZY):
        value = getattr(vibiso, name)
        if inspect.isfunction(value):
            first = next(iter(inspect.signature(value).parameters), None)
            if first == "system":
                yield name, value


def test_every_public_analysis_is_listed():
    names = dict(_system_functions())
    assert set(names) <= set(ANALYSES) | set(REQUIRED), set(names) - set(ANALYSES)
    assert set(ANALYSES) <= set(names)
    assert not set(ANALYSES) & set(REQUIRED)
    assert all(inspect.isfunction(getattr(vibiso, name)) for name in REQUIRED)
    for name in ANALYSES:  # nothing but the System is required
        required = [p.name for p in inspect.signature(names[name]).parameters.values()
                    if p.default is inspect.Parameter.empty
                    and p.kind is not inspect.Parameter.KEYWORD_ONLY]
        assert required == ["system"], (name, required)


@pytest.fixture(scope="module")
def models():
    return {path.name: (vibiso.load(path), tomllib.loads(path.read_text(encoding="utf-8")))
            for path in MODELS}


@pytest.mark.parametrize("analysis", sorted(ANALYSES))
@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.relative_to(EXAMPLES).as_posix())
def test_every_analysis_runs_with_the_system_alone(models, path, analysis):
    system, document = models[path.name]
    table = ANALYSES[analysis]
    if table == "foundation" and not document.get(table):  # nothing to couple to: said so
        with pytest.raises(vibiso.AnalysisError, match=r"the model has no \[foundation\]"):
            getattr(vibiso, analysis)(system)
        return
    result = getattr(vibiso, analysis)(system)
    if table == "shock" and not document.get(table):  # no case: no run
        assert result == ()
        return
    assert result is not None
    if table == "shock":
        assert len(result) == len(document["shock"])
    if analysis == "frf":  # the default grid, loads and outputs
        np.testing.assert_array_equal(result.frequencies_hz, model_frequencies(system))
        assert result.outputs == default_outputs(system)
        labels = [label for case in default_excitation(system).values() for label in case]
        assert result.inputs == tuple(dict.fromkeys(labels))
    if analysis == "load_response":
        assert result.inputs == tuple(default_excitation(system))


def _ordinary_bodies(document):
    """The bodies that are not an intermediate mass (two-stage isolators add those)."""
    return [body["name"] for body in document["bodies"]]


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.relative_to(EXAMPLES).as_posix())
def test_default_excitation_is_the_forcing_or_unit_loads(models, path):
    system, document = models[path.name]
    cases = default_excitation(system)
    if document.get("forcing"):
        assert list(cases) == [entry["name"] for entry in document["forcing"]]
        for entry, case in zip(document["forcing"], cases.values()):
            given = entry["input"]
            given = {given: 1.0} if isinstance(given, str) else given
            expected = {label: value * entry.get("amplitude", 1.0)
                        for label, value in given.items()}
            assert case == pytest.approx(expected)
    else:
        labels = [f"{body}.{load}" for body in _ordinary_bodies(document) for load in LOADS]
        assert cases == {label: {label: 1.0} for label in labels}
    together = default_excitation(system, combined=True)
    assert list(together) == ["model loads"]
    for label, amplitude in together["model loads"].items():
        assert amplitude == pytest.approx(sum(c.get(label, 0) for c in cases.values()))


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.relative_to(EXAMPLES).as_posix())
def test_statics_solves_the_gravity_and_every_load_case(models, path):
    system, document = models[path.name]
    gravity = np.array(document.get("gravity", [0.0, 0.0, -9.81]), dtype=float)
    cases = [("gravity", gravity, {})] + [
        (case["name"], np.array(case.get("acceleration", [0.0, 0.0, 0.0]), dtype=float)
         + (gravity if case.get("gravity", True) else 0.0), case.get("loads", {}))
        for case in document.get("load_cases", [])]
    results = vibiso.solve_static(system)
    assert len(results) == 1 + len(document.get("load_cases", []))
    stiffness = vibiso.assemble(system).stiffness
    names = [body.name for body in system.bodies]
    for result, (name, acceleration, loads) in zip(results, cases):
        force = np.zeros(6 * len(names))
        for n, body in enumerate(system.bodies):  # m a at each CoG
            force[6 * n:6 * n + 3] = body.mass * acceleration
        for label, value in loads.items():
            body, _, load = label.partition(".")
            force[6 * names.index(body) + LOADS.index(load)] += value
        expected = np.linalg.solve(stiffness, force)
        assert result.case == name
        scale = np.abs(expected).max()
        np.testing.assert_allclose(result.displacements, expected, rtol=1e-9,
                                   atol=1e-12 * scale)


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.relative_to(EXAMPLES).as_posix())
def test_the_forcing_check_checks_every_forcing_entry(models, path):
    system, document = models[path.name]
    entries = document.get("forcing", [])
    checks = vibiso.check_forcing(system)
    assert len(checks) == len(entries)
    for check, entry in zip(checks, entries):
        assert check.forcing.name == entry["name"]
        expected = entry.get("frequency_hz") or entry["rpm"] * entry.get("order", 1.0) / 60
        assert check.forcing.frequency_hz == pytest.approx(expected, rel=1e-14)
