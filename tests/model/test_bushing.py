"""Offset isolators done right: the bushing formulation (issue 4, item 5).

A bushing's stiffness acts at its elastic centre, carried rigidly to both
bodies.  Each claim is checked against something independent of
``elements.element_maps``: rigid motions written out with ``np.cross``,
the paper's formulation where the two must agree, the conservation of force
and moment (statics, and Newton's second law at a frequency), and the
model file's error contract.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from numpy.typing import NDArray

import vibiso
from tests.io.test_model_file import changed, expect_error, single_stage, two_stage, write
from tests.strategies import rotations, spd_matrices, systems
from vibiso import Isolator, ModelError, RigidBody, System
from vibiso.analysis.static import solve_static
from vibiso.engine.elements import element_map
from vibiso.model.cases import LoadCase
from vibiso.model.system import LOAD_NAMES

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PROPERTY = settings(max_examples=30, deadline=None)

_COORD = st.floats(-2.0, 2.0)
_POINTS = st.tuples(_COORD, _COORD, _COORD).map(np.array)
_SMALL = st.floats(-1e-3, 1e-3)
_ROTATION_VECTORS = st.tuples(_SMALL, _SMALL, _SMALL).map(np.array)


def rigid_motion(system: System, translation: NDArray[np.float64],
                 rotation: NDArray[np.float64], about: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(ndof,)`` every body translated with the point ``about`` and turned about it."""
    q = np.zeros(system.ndof)
    for n, body in enumerate(system.bodies):
        q[6 * n:6 * n + 3] = translation + np.cross(rotation, body.cog - about)
        q[6 * n + 3:6 * n + 6] = rotation
    return q


def rigid_basis(system: System) -> NDArray[np.float64]:
    """``(ndof, 6)`` the rigid motions of all bodies together, about the origin."""
    zero, unit = np.zeros(3), np.eye(3)
    return np.column_stack([rigid_motion(system, unit[k], zero, zero) for k in range(3)]
                           + [rigid_motion(system, zero, unit[k], zero) for k in range(3)])


def with_formulation(system: System, formulation: str, only=lambda iso: True) -> System:
    return dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(iso, formulation=formulation) if only(iso) else iso
        for iso in system.isolators))


def pair(point_a, point_b, stiffness, axes, formulation="bushing", centre=None) -> System:
    """Two free bodies joined by one isolator."""
    bodies = (RigidBody("A", 10.0, [1.0, 2.0, 2.5], cog=[0.3, -0.2, 1.0]),
              RigidBody("B", 20.0, [3.0, 2.0, 4.0], cog=[-0.5, 0.4, -0.7]))
    iso = Isolator("I", "A", point_a, stiffness, body_b="B", point_b=point_b, axes=axes,
                   formulation=formulation, elastic_centre=centre)
    return System(bodies=bodies, isolators=(iso,))


# ---------------------------------------------------------------------------
# A rigid motion of both bodies strains a bushing not at all
# ---------------------------------------------------------------------------

@PROPERTY
@given(_POINTS, _POINTS, st.one_of(st.none(), _POINTS), rotations(), spd_matrices(),
       _POINTS, _POINTS, _ROTATION_VECTORS)
def test_rigid_motion_gives_a_bushing_no_deflection_or_force(
        point_a, point_b, centre, axes, shape, translation, about, rotation) -> None:
    stiffness = 1e6 * shape
    bushing = pair(point_a, point_b, stiffness, axes, "bushing", centre)
    paper = pair(point_a, point_b, stiffness, axes, "paper")
    q = rigid_motion(bushing, 1e-3 * translation, rotation, about)
    d_bushing = element_map(bushing, bushing.isolators[0]).local @ q
    assert_allclose(d_bushing, 0.0, atol=1e-15)
    assert_allclose(stiffness @ d_bushing, 0.0, atol=1e-15 * 1e6 * 10)
    # The paper's element is strained by the rotation times the offset of its points.
    emap = element_map(paper, paper.isolators[0])
    expected = axes.T @ np.cross(rotation, point_a - point_b)
    assert_allclose(emap.local @ q, np.r_[expected, 0.0, 0.0, 0.0], atol=1e-15)
    assume(np.linalg.norm(expected) > 1e-6)
    assert np.linalg.norm(emap.local @ q) > 1e-6


@PROPERTY
@given(st.lists(st.tuples(_POINTS, _POINTS, rotations(), spd_matrices()), min_size=1,
                max_size=3))
def test_free_pair_of_bodies_on_bushings_has_six_rigid_null_vectors(elements) -> None:
    bodies = (RigidBody("A", 10.0, [1.0, 2.0, 2.5], cog=[0.3, -0.2, 1.0]),
              RigidBody("B", 20.0, [3.0, 2.0, 4.0], cog=[-0.5, 0.4, -0.7]))
    isolators = [Isolator(f"I{n}", "A", a, 1e6 * shape, body_b="B", point_b=b, axes=axes,
                          formulation="bushing")
                 for n, (a, b, axes, shape) in enumerate(elements)]
    system = System(bodies=bodies, isolators=tuple(isolators))
    k = vibiso.assemble(system).stiffness
    scale = np.abs(k).max()
    assert_allclose(k, k.T, rtol=0.0, atol=1e-12 * scale)
    eigenvalues = np.linalg.eigvalsh(0.5 * (k + k.T))
    assert eigenvalues.min() > -1e-10 * scale
    # Exactly six zero eigenvalues, and they are the rigid motions: K R = 0 and
    # rank(R) = 6, so the null space is spanned by R.
    assert np.sum(eigenvalues < 1e-10 * scale) == 6
    basis = rigid_basis(system)
    assert np.linalg.matrix_rank(basis) == 6
    assert_allclose(k @ basis, 0.0, atol=1e-10 * scale)
    # The same elements in the paper's formulation: rigid rotations strain them.
    paper = with_formulation(system, "paper")
    offsets = max(np.linalg.norm(a - b) for a, b, _, _ in elements)
    assume(offsets > 0.05)
    assert np.abs(vibiso.assemble(paper).stiffness @ basis).max() > 1e-6 * scale


# ---------------------------------------------------------------------------
# Coincident points: the two formulations are the same element
# ---------------------------------------------------------------------------

def assert_same_matrices(one: System, other: System) -> None:
    for name in ("mass", "stiffness", "structural", "damping"):
        np.testing.assert_array_equal(getattr(vibiso.assemble(one), name),
                                      getattr(vibiso.assemble(other), name), err_msg=name)


@PROPERTY
@given(systems(coincident_points=True))
def test_coincident_points_give_identical_matrices(system: System) -> None:
    assert_same_matrices(with_formulation(system, "bushing"), system)
    at_point = dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(iso, formulation="bushing", elastic_centre=iso.point_a.copy())
        for iso in system.isolators))
    assert_same_matrices(at_point, system)


def test_a_bushing_centre_away_from_coincident_points_changes_the_element() -> None:
    """The identity above is not vacuous: the elastic centre is what is used."""
    stiffness = [1e6, 2e6, 3e6, 1e4, 2e4, 3e4]
    paper = pair([0.0, 0.0, 0.1], [0.0, 0.0, 0.1], stiffness, np.eye(3), "paper")
    moved = pair([0.0, 0.0, 0.1], [0.0, 0.0, 0.1], stiffness, np.eye(3), "bushing",
                 [0.0, 0.0, 0.3])
    assert not np.allclose(vibiso.assemble(moved).stiffness, vibiso.assemble(paper).stiffness)


def test_two_stage_formulation_passes_through_and_changes_nothing() -> None:
    data = tomllib.loads((EXAMPLES / "paper_two_stage.toml").read_text())
    paper = vibiso.load(data)
    for entry in data["isolators"]:
        entry["formulation"] = "bushing"
    bushing = vibiso.load(data)
    assert {iso.formulation for iso in bushing.isolators} == {"bushing"}
    assert_same_matrices(bushing, paper)


def test_bushing_keeps_following_its_points_when_replaced() -> None:
    """The default elastic centre is the midpoint of the points the copy has."""
    iso = Isolator("I", "A", [0.0, 0.0, 0.0], [1.0] * 6, body_b="B", point_b=[0.0, 2.0, 0.0],
                   formulation="bushing")
    assert_allclose(iso.force_points, [[0.0, 1.0, 0.0]] * 2)
    moved = dataclasses.replace(iso, point_b=[0.0, 4.0, 0.0])
    assert_allclose(moved.force_points, [[0.0, 2.0, 0.0]] * 2)
    back = dataclasses.replace(iso, formulation="paper")
    assert_allclose(back.force_points, [[0.0, 0.0, 0.0], [0.0, 2.0, 0.0]])


# ---------------------------------------------------------------------------
# Moment equilibrium: what reaches the foundation is what was applied
# ---------------------------------------------------------------------------

def applied(label: str, cog: NDArray[np.float64], about: NDArray[np.float64]) -> NDArray:
    """A unit load at ``cog`` as force and moment about ``about``."""
    load = np.eye(6)[LOAD_NAMES.index(label)]
    return np.r_[load[:3], load[3:] + np.cross(cog - about, load[:3])]


@pytest.fixture(scope="module")
def rafted_bushing() -> System:
    """The paper's rafted example with every upper isolator a bushing, from the file."""
    data = tomllib.loads((EXAMPLES / "paper_rafted.toml").read_text())
    for entry in data["isolators"]:
        if entry.get("body_b") == "raft":
            entry["formulation"] = "bushing"
    return vibiso.load(data)


def test_rafted_bushing_file_is_the_replaced_system(rafted, rafted_bushing) -> None:
    assert sum(iso.formulation == "bushing" for iso in rafted_bushing.isolators) == 6
    assert_same_matrices(rafted_bushing,
                         with_formulation(rafted, "bushing", lambda iso: not iso.grounded))


def test_rafted_bushing_strain_energy_adds_up_to_each_mode(rafted_bushing) -> None:
    """modal.strain_energy sees the bushing's deflection: with mass-normalised
    shapes the isolators' ``d^T K_e d`` sum to ``w^2`` of the eigensolution."""
    from vibiso.engine.modes import strain_energy

    modes = vibiso.solve_modes(rafted_bushing)
    omega2 = (2 * np.pi * modes.frequencies_hz) ** 2
    raw = []
    for iso in rafted_bushing.isolators:
        emap = element_map(rafted_bushing, iso)
        d = emap.local @ modes.shapes[emap.dofs]
        raw.append(np.einsum("ik,ij,jk->k", d, iso.stiffness, d))
    raw = np.array(raw)
    assert_allclose(raw.sum(axis=0), omega2, rtol=1e-9)
    assert_allclose(strain_energy(rafted_bushing, modes), raw / omega2, rtol=1e-9, atol=1e-12)


ABOUT = [np.zeros(3), np.array([0.4, -1.3, 2.1])]


@pytest.mark.parametrize("label", LOAD_NAMES)
def test_rafted_bushing_passes_every_static_load_whole(rafted_bushing, label) -> None:
    machine = rafted_bushing.body("machine")
    forces = vibiso.transmitted_forces(rafted_bushing, [0.0], f"machine.{label}")
    for about in ABOUT:
        assert_allclose(forces.resultant(about)[0].real, applied(label, machine.cog, about),
                        atol=1e-9)
    (_, case) = solve_static(rafted_bushing, np.zeros(3), [LoadCase(
        name=label, loads={f"machine.{label}": 1.0}, gravity=False)])
    assert_allclose(case.ground_reaction, applied(label, machine.cog, np.zeros(3)), atol=1e-9)


def test_rafted_paper_does_not(rafted) -> None:
    """The number docs/model-file.md quotes: 1.11 N m of a 1 N m moment about x."""
    moment = vibiso.transmitted_forces(rafted, [0.0], "machine.Mx").resultant()[0].real
    assert round(moment[3], 2) == pytest.approx(1.11)
    assert "1.11 N m" in (EXAMPLES.parent / "docs" / "model-file.md").read_text()


def grounded_offset(formulation: str) -> System:
    """A body on four grounded isolators whose two points (and centres) all differ."""
    body = RigidBody("machine", 500.0, [40.0, 60.0, 80.0], cog=[0.1, -0.2, 0.6])
    corners = [(0.5, 0.4), (0.5, -0.4), (-0.5, 0.4), (-0.5, -0.4)]
    isolators = []
    for n, (x, y) in enumerate(corners):
        extra = {} if formulation == "paper" or n % 2 else \
            {"elastic_centre": [x + 0.05, y, 0.15]}
        isolators.append(Isolator(
            f"I{n + 1}", "machine", [x, y, 0.2], [2e6, 5e5, 7e5, 2e3, 3e3, 4e3],
            point_b=[1.2 * x, y + 0.1, 0.0], axes=vibiso.isolator_axes(
                rotations_deg=[("x", 20.0 * (-1) ** n), ("z", 10.0 * n)]),
            loss_factor=0.1, damping=[50.0] * 6, formulation=formulation, **extra))
    return System(bodies=(body,), isolators=tuple(isolators))


@pytest.mark.parametrize("label", LOAD_NAMES)
def test_grounded_bushings_report_forces_where_they_act(label) -> None:
    """Newton: the foundation receives the applied load plus the inertia force,
    ``L + w^2 M q``, at every frequency; the ground reaction too, statically."""
    system = grounded_offset("bushing")
    freq = np.array([0.0, 3.0, 11.0, 40.0])
    forces = vibiso.transmitted_forces(system, freq, f"machine.{label}")
    q = vibiso.frf(system, freq, [f"machine.{label}"], system.dof_labels).values[:, :, 0]
    omega = 2 * np.pi * freq
    inertia = (omega[:, None] ** 2) * (q @ vibiso.assemble(system).mass.T)
    body = system.body("machine")
    for about in ABOUT:
        expected = applied(label, body.cog, about) + np.array(
            [np.r_[f[:3], f[3:] + np.cross(body.cog - about, f[:3])] for f in inertia])
        scale = np.abs(expected).max()
        assert_allclose(forces.resultant(about), expected, rtol=0.0, atol=1e-9 * scale)
    (_, case) = solve_static(system, np.zeros(3), [LoadCase(
        name=label, loads={f"machine.{label}": 1.0}, gravity=False)])
    assert_allclose(case.ground_reaction, applied(label, body.cog, np.zeros(3)), atol=1e-9)
    centres = [iso.force_points[1] for iso in system.isolators]
    assert_allclose(forces.points, centres)


def test_grounded_paper_elements_with_offset_points_do_not_balance() -> None:
    """The check above has teeth: the paper's offset elements fail it."""
    system = grounded_offset("paper")
    reaction = vibiso.transmitted_forces(system, [0.0], "machine.Mz").resultant()[0].real
    assert np.abs(reaction - applied("Mz", system.body("machine").cog, np.zeros(3))).max() > 1e-3


# ---------------------------------------------------------------------------
# The model file
# ---------------------------------------------------------------------------

I1 = 'isolators[0] "I1"'


def test_model_file_keys_load(tmp_path: Path) -> None:
    model = changed(single_stage(), "isolators", 0, "formulation", value="bushing")
    model = changed(model, "isolators", 0, "point_b", value=[1.0, 0.5, -0.4])
    model = changed(model, "isolators", 1, "formulation", value="bushing")
    model = changed(model, "isolators", 1, "elastic_centre", value=[1.0, -0.5, -0.1])
    system = vibiso.load(write(tmp_path, model))
    first, second, third = system.isolators[:3]
    assert (first.formulation, first.elastic_centre) == ("bushing", None)
    assert_allclose(first.force_points, [[1.0, 0.5, -0.2]] * 2)
    assert_allclose(second.elastic_centre, [1.0, -0.5, -0.1])
    assert (third.formulation, third.elastic_centre) == ("paper", None)


@pytest.mark.parametrize("entry, where, message", [
    pytest.param({"formulation": "bushng"}, f"{I1}.formulation",
                 r'unknown formulation "bushng" \(did you mean "bushing"\?\); '
                 r'use "paper" or "bushing"$', id="misspelt"),
    pytest.param({"formulation": "Bushing"}, f"{I1}.formulation",
                 r'unknown formulation "Bushing" \(did you mean "bushing"\?\)', id="case"),
    pytest.param({"formulation": 1}, f"{I1}.formulation", r"input should be a valid string",
                 id="not-a-string"),
    pytest.param({"elastic_centre": [0.0, 0.0, 0.0]}, f"{I1}.elastic_centre",
                 r'an elastic centre goes with formulation = "bushing"', id="paper-with-centre"),
    pytest.param({"formulation": "paper", "elastic_centre": [0.0, 0.0, 0.0]},
                 f"{I1}.elastic_centre", r'an elastic centre goes with formulation = "bushing"',
                 id="explicit-paper-with-centre"),
    pytest.param({"formulation": "bushing", "elastic_centre": [0.0, 0.0]},
                 f"{I1}.elastic_centre", r"expected 3 values, got 2 values", id="two-values"),
    pytest.param({"formulation": "bushing", "elastic_centre": [0.0, math.nan, 0.0]},
                 f"{I1}.elastic_centre", r"values must be finite", id="nan"),
    pytest.param({"formulation": "bushing", "elastic_centre": [0.0, 0.0, -math.inf]},
                 f"{I1}.elastic_centre", r"values must be finite", id="inf"),
    pytest.param({"formulation": "bushing", "elastic_centre": ["0", 0.0, 0.0]},
                 f"{I1}.elastic_centre", r"expected numbers, got a string", id="string"),
    pytest.param({"formulation": "bushing", "elastic_centre": 0.5}, f"{I1}.elastic_centre",
                 r"input should be a valid list", id="scalar"),
])
def test_model_file_errors(tmp_path: Path, entry, where, message) -> None:
    model = single_stage()
    model["isolators"][0].update(entry)
    expect_error(tmp_path, model, where, message)


def test_two_stage_rejects_an_elastic_centre(tmp_path: Path) -> None:
    model = two_stage()
    model["isolators"][0].update(formulation="bushing", elastic_centre=[1.0, 0.5, 0.0])
    expect_error(tmp_path, model, f"{I1}.elastic_centre",
                 r"a two-stage isolator's springs act at their own points")


def test_two_stage_rejects_a_bad_formulation(tmp_path: Path) -> None:
    model = changed(two_stage(), "isolators", 0, "formulation", value="strut")
    expect_error(tmp_path, model, f"{I1}.formulation",
                 r'unknown formulation "strut"; use "paper" or "bushing"$')


def test_api_errors_name_the_isolator() -> None:
    with pytest.raises(ModelError, match=r'^isolator "I"\.formulation: unknown formulation None'):
        Isolator("I", "A", [0.0, 0.0, 0.0], [1.0] * 6, formulation=None)
    with pytest.raises(ModelError, match=r'^isolator "I"\.elastic_centre: an elastic centre'):
        Isolator("I", "A", [0.0, 0.0, 0.0], [1.0] * 6, elastic_centre=[0.0, 0.0, 1.0])
