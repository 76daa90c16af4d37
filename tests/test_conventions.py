"""One convention per idea (issue 8, item 3): result types, labels, argument order,
keyword-only options, the method every result records, mode-last effective masses."""

from __future__ import annotations

import dataclasses
import inspect
import re

import numpy as np
import pytest

import vibiso
from vibiso.analysis.excitation import EngineOrder, order_response
from vibiso.analysis.foundation import springs_foundation
from vibiso.analysis.foundation.coupling import FoundationResponse, foundation_response
from vibiso.analysis.foundation.insertion import (
    bolted_response,
    insertion_loss,
    rigid_insertion_loss,
)
from vibiso.analysis.harmonic import HarmonicResponse
from vibiso.analysis.random_vibration import random_response
from vibiso.engine.modes import effective_mass

FREQ = np.array([0.5, 2.0, 9.0, 30.0])

#: Exported types that no solver makes: the values a user builds, and the
#: parts of a result (``IsolatorLoads`` is one isolator of a ``StaticResult``).
#: They have no ``method`` (docs/develop.md, "Arrays, units and results").
NOT_SOLVER_RESULTS = {
    "System", "RigidBody", "Isolator", "FrequencyTable", "Matrices", "SparseMatrices",
    "ElementMap",
    "LoadCase", "IsolatorLoads", "Forcing", "PointLoad", "Unbalance", "EngineOrder",
    "BaseMotion", "Foundation", "FoundationModel",
    "Pulse", "Record",  # shock excitations a user builds (or reads with read_record)
    "ShockCase", "Point", "Peak", "Exceedance",  # shock: a case, a point; parts of a result
    "DesignSpectrum",  # a design shock spectrum a user builds (or reads from a table)
}
# Parametrised model files (issue 10, item 1): a model and its parts, not results.
NOT_SOLVER_RESULTS |= {"ParametrisedModel", "ExpressionSite", "Expression", "SystemTangent"}
# Design studies (issue 10, items 4-6): the study file's parts, the catalogue, a sample's
# scatter and the runner (its method is where it runs), and the parts of a study's result.
NOT_SOLVER_RESULTS |= {"Study", "Variable", "CatalogueChoice", "Objective", "Constraints",
                       "ParetoSpec", "Catalogue", "CataloguePart", "DesignModel", "Perturbation",
                       "Runner", "LocalSolve", "Statistics"}
# The solver plan (issue 17 item 3): what analyses share, not a result.
NOT_SOLVER_RESULTS |= {"Plan"}


def _has_method(cls: type) -> bool:
    fields = {f.name for f in dataclasses.fields(cls)} if dataclasses.is_dataclass(cls) else set()
    return "method" in fields or isinstance(getattr(cls, "method", None), property)


def _without_method(names: list[str], namespace: object) -> list[str]:
    return [name for name in names
            if inspect.isclass(getattr(namespace, name))
            and not issubclass(getattr(namespace, name), (BaseException, Warning))
            and name not in NOT_SOLVER_RESULTS and not _has_method(getattr(namespace, name))]


def test_every_result_type_says_its_method():
    assert _without_method(vibiso.__all__, vibiso) == []


def test_every_returned_type_is_a_result_or_a_listed_value_type():
    """What a public function returns is either listed above or has a method."""
    returned = set()
    for name in vibiso.__all__:
        obj = getattr(vibiso, name)
        if inspect.isfunction(obj):  # annotations are strings (from __future__ import annotations)
            hint = str(inspect.signature(obj).return_annotation)
            returned |= set(re.findall(r"\b[A-Z]\w+", hint)) & set(vibiso.__all__)
    assert {"StaticResult", "Modes", "EffectiveMass", "OrderResponse", "RandomResponse",
            "FoundationResponse", "InsertionLoss", "ForcingCheck"} <= returned
    assert _without_method(sorted(returned), vibiso) == []


def test_the_method_check_can_fail():
    @dataclasses.dataclass(frozen=True)
    class Bare:
        values: int

    namespace = type("Namespace", (), {"Bare": Bare, "StaticResult": vibiso.StaticResult})
    assert _without_method(["Bare", "StaticResult"], namespace) == ["Bare"]


def test_every_result_records_the_method_that_ran(single_stage):
    static = vibiso.solve_static(single_stage)[0]
    assert static.method == "dense symmetric"
    modes = vibiso.solve_modes(single_stage)
    mass = effective_mass(single_stage, modes)
    assert mass.method == modes.method
    (check,) = vibiso.check_forcing(single_stage, vibiso.Forcing("f", 17.0, {"machine.Fz": 1.0}))
    assert check.method in vibiso.engine.solvers.METHODS
    loss = rigid_insertion_loss(single_stage, FREQ, "machine.Fz", method="direct")
    assert loss.method == "direct"


# --- harmonic result types ------------------------------------------------------

def _oscillator():
    body = vibiso.RigidBody("m", 100.0, [12.0, 15.0, 20.0], cog=[0.1, -0.2, 0.4])
    iso = vibiso.Isolator("k", "m", [0.1, -0.2, 0.4], [4e5, 3e5, 2e5, 5e3, 6e3, 7e3],
                          loss_factor=0.05)
    return vibiso.System((body,), (iso,))


def test_order_response_is_speed_first_with_one_input_per_order():
    system, rpm = _oscillator(), np.array([600.0, 900.0, 1800.0])
    first = EngineOrder(1, "m", force=[0, 0, 50])
    second = EngineOrder(2.5, "m", force=[0, 30, 80], point=[0.5, 0, 0])
    result = order_response(system, rpm, [first, second], method="direct")
    assert isinstance(result, HarmonicResponse)
    assert result.values.shape == (3, len(result.outputs), 2)
    assert result.inputs == ("order 1", "order 2.5")
    assert result.method == "direct"
    np.testing.assert_allclose(result.frequencies_hz, rpm / 60)
    np.testing.assert_allclose(result.order_frequencies_hz, np.outer(rpm / 60, [1, 2.5]))
    # each column against the order solved alone, at its own frequencies
    alone = order_response(system, rpm, second, method="direct")
    np.testing.assert_allclose(result.values[..., 1], alone.values[..., 0], rtol=1e-12)
    velocity = result.motion("m.z", "order 2.5", kind="velocity")
    expected = 1j * 2 * np.pi * 2.5 * rpm / 60 * result.displacements[:, 2, 1]
    np.testing.assert_allclose(velocity, expected, rtol=1e-12)
    np.testing.assert_allclose(result.response("order 2.5").frequencies_hz, 2.5 * rpm / 60)
    forces = result.transmitted_forces("order 2.5")
    np.testing.assert_allclose(forces.frequencies_hz, 2.5 * rpm / 60)
    np.testing.assert_allclose(forces.values, result.transmitted[..., 1])


def test_random_response_is_a_view_of_its_harmonic_response():
    system = _oscillator()
    grid = np.linspace(1.0, 40.0, 50)
    psd = np.linspace(1.0, 2.0, 50)
    result = random_response(system, grid, psd, np.eye(6)[2], method="direct")
    h = vibiso.load_response(system, grid, np.eye(6)[2], method="direct")
    assert result.method == "direct" == result.response.method
    assert result.outputs == h.outputs and result.inputs == h.inputs
    np.testing.assert_allclose(result.values[..., 0], np.abs(h.values[..., 0]) ** 2
                               * psd[:, None], rtol=1e-12)
    np.testing.assert_allclose(result.transmitted_psd,
                               np.abs(h.transmitted[..., 0]) ** 2 * psd[:, None, None],
                               rtol=1e-12)


def _springs(system):
    names = [iso.name for iso in system.isolators if iso.grounded]
    return springs_foundation(names, [5e6] * 3, loss_factor=0.1)


@pytest.mark.parametrize("inputs, label", [("machine.Fz", "machine.Fz"),
                                           ({"machine.Fy": 1.0, "machine.Mz": 2j},
                                            "load case")])
def test_foundation_response_has_an_input_axis(two_stage, inputs, label):
    foundation = _springs(two_stage)
    result = foundation_response(two_stage, foundation, FREQ, inputs)
    assert isinstance(result, FoundationResponse) and isinstance(result, HarmonicResponse)
    assert result.inputs == (label,)
    npoints = len(foundation.points)
    assert result.values.shape == (len(FREQ), 2 * 3 * npoints + two_stage.ndof, 1)
    point = foundation.points[1]
    np.testing.assert_array_equal(result.select(f"{point}.Fz", label), result.forces[:, 1, 2])
    np.testing.assert_array_equal(result.select(f"{point}.y", label),
                                  result.displacements_at_points[:, 1, 1])
    np.testing.assert_array_equal(result.select("machine.rx", label),
                                  result.displacements[:, 3])


def test_bolted_response_and_insertion_loss_take_inputs_and_keywords(two_stage):
    foundation = _springs(two_stage)
    bolted = bolted_response(two_stage, foundation, FREQ, "machine.Fz", body="machine")
    assert bolted.inputs == ("machine.Fz",)
    assert bolted.values.shape[2] == 1
    loss = insertion_loss(two_stage, foundation, FREQ, inputs="machine.Fz", measure="force",
                          method="direct")
    assert loss.method == "direct"


# --- one name per idea, options keyword-only ----------------------------------------

def test_inputs_is_the_name_and_one_label_still_works(single_stage):
    by_position = vibiso.transmitted_forces(single_stage, FREQ, "machine.Fz")
    by_name = vibiso.transmitted_forces(single_stage, FREQ, inputs="machine.Fz")
    np.testing.assert_array_equal(by_position.values, by_name.values)
    assert by_name.inputs == ("machine.Fz",)
    summary = vibiso.transmitted_summary(single_stage, FREQ, inputs={"machine.Fz": 1.0})
    np.testing.assert_allclose(summary.summed_magnitude, np.abs(by_name.values).sum(axis=1))


@pytest.mark.parametrize("call", [
    lambda s: vibiso.frf(s, FREQ, ["machine.Fz"], ["machine.z"], "mobility"),
    lambda s: vibiso.frf(s, FREQ, ["machine.Fz"], ["machine.z"], "mobility"),
    lambda s: vibiso.transmitted_forces(s, FREQ, "machine.Fz", None, "direct"),
    lambda s: vibiso.transmitted_forces(s, FREQ, "machine.Fz", None, "direct"),
    lambda s: vibiso.solve_modes(s, 10.0),
    lambda s: vibiso.solve_modes(s, 10.0),
    lambda s: vibiso.load_response(s, FREQ, np.eye(s.ndof)[2], "direct"),
    lambda s: vibiso.acceleration_transmissibility(s, FREQ, (0, 0, 0)),
])
def test_options_are_keyword_only(single_stage, call):
    with pytest.raises(TypeError):
        call(single_stage)


def test_effective_mass_is_mode_last_like_the_shapes(single_stage):
    modes = vibiso.solve_modes(single_stage)
    mass = effective_mass(single_stage, modes)
    assert mass.masses.shape == (6, len(modes.frequencies_hz)) == (6, modes.shapes.shape[1])
    np.testing.assert_allclose(mass.mass_fractions, mass.masses / mass.totals[:, None])


def test_frequency_table_names_its_grid_frequencies_hz(tmp_path):
    table = vibiso.FrequencyTable(frequencies_hz=[10.0, 100.0], ratio=[1.0, 1.2],
                                  loss_factor=[0.1, 0.2])
    np.testing.assert_array_equal(table.frequencies_hz, [10.0, 100.0])
    assert not hasattr(table, "frequency_hz")


# --- one sign convention for isolator forces, static and dynamic ---------------------

def test_isolator_forces_act_on_body_a_and_transmitted_forces_on_the_foundation():
    """Under its weight a mount is compressed (d_p < 0) and pushes body_a up (+p); the
    0 Hz dynamic force is the static one, and the foundation is pushed down."""
    system = _oscillator()
    weight = 100.0 * 9.81
    static = vibiso.solve_static(system, gravity=(0.0, 0.0, -9.81))[0].isolator("k")
    assert static.deflection[0] < 0 < static.forces[0]
    assert static.forces[0] == pytest.approx(weight, rel=1e-12)
    load = np.zeros(6)
    load[2] = -weight
    dynamic = vibiso.load_response(system, [0.0], load, method="direct")
    np.testing.assert_allclose(dynamic.isolator_force("k")[0].real, static.forces,
                               atol=1e-9 * weight)
    np.testing.assert_allclose(dynamic.deflection("k")[0].real, static.deflection,
                               atol=1e-12)
    on_foundation = dynamic.transmitted_forces().values[0, 0]
    assert on_foundation[2].real == pytest.approx(-weight, rel=1e-9)
    np.testing.assert_allclose(
        on_foundation, vibiso.transmitted_forces(system, [0.0], {"m.Fz": -weight}).values[0, 0],
        rtol=1e-12)
