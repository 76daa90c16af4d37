"""Rigid-body modes are the motions that meet no stiffness (issue 9).

Real low modes of badly scaled models (a light intermediate mass, stiffnesses
from 1 to 1e12 N/m) keep their true frequencies, checked against closed forms
and against inverse iteration on the assembled matrices; true rigid-body
motions (a free body, a body on one spring, a pair joined only to each other,
a mechanism) are still found, and a grounded chain has none.
"""

import tomllib
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

import vibiso
from vibiso.engine import rigid
from vibiso.engine.eigen import solve_eigenpairs
from vibiso.engine.rigid import (
    has_rigid_body_modes,
    rigid_body_modes,
    rigid_motions,
    stiffness_root,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
Body, Isolator = vibiso.RigidBody, vibiso.Isolator


def _light_two_stage() -> vibiso.System:
    """The paper's two-stage example with 0.1 kg intermediate masses (issue 9)."""
    data = tomllib.loads((EXAMPLES / "paper_two_stage.toml").read_text())
    for iso in data["isolators"]:
        iso["intermediate"] = {"mass": 0.1, "inertia": [1.7e-6, 1.7e-6, 1.7e-6]}
    return vibiso.load(data)


def _inverse_iteration(system, shift, start):
    """An eigenpair of (K, M) near ``shift`` by inverse iteration with a dense LU of
    the assembled ``K - shift M``: a second method, independent of vibiso's solver."""
    mats = vibiso.assemble(system)
    lu = scipy.linalg.lu_factor(mats.stiffness - shift * mats.mass)
    x = np.asarray(start, dtype=float)
    for _ in range(8):
        x = scipy.linalg.lu_solve(lu, mats.mass @ x)
        x = x / np.sqrt(x @ mats.mass @ x)
    # Rayleigh quotient from the residual of the shifted system (no large cancellation).
    return shift + 1.0 / (x @ mats.mass @ scipy.linalg.lu_solve(lu, mats.mass @ x))


def _stable_small_root(a, b, c):
    """The small root of ``a x^2 + b x + c`` (b < 0 < a, c), without cancellation."""
    big = (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)
    return c / (a * big)


# --- real low modes ------------------------------------------------------------------------

def test_light_two_stage_fundamental_is_not_taken_for_a_rigid_mode():
    system = _light_two_stage()  # a RigidBodyModeWarning would fail here (warnings are errors)
    assert not has_rigid_body_modes(system)
    modes = vibiso.solve_modes(system)
    assert modes.nrigid == 0 and modes.method == "dense square-root"
    assert modes.frequencies_hz[0] == pytest.approx(3.56, abs=0.005)
    for k in range(6):  # every machine mode against inverse iteration
        lam = (2 * np.pi * modes.frequencies_hz[k]) ** 2
        reference = _inverse_iteration(system, lam * (1 - 1e-3), modes.shapes[:, k])
        assert lam == pytest.approx(reference, rel=1e-10)
    gravity = vibiso.solve_static(system)[0]
    weight = vibiso.assemble(system).mass @ np.tile(np.r_[system.gravity, 0, 0, 0],
                                                    len(system.bodies))
    np.testing.assert_allclose(vibiso.assemble(system).stiffness @ gravity.displacements, weight,
                               rtol=0, atol=1e-9 * system.total_mass * 9.81)


def test_light_two_stage_modal_frf_is_the_direct_solve():
    """The eigenpairs give ``sum phi phi^T / (w_k^2 - w^2)`` equal to the direct
    ``(K - w^2 M)^-1`` to 1e-9 (norm-wise at each frequency, as in test_solvers)."""
    system = _light_two_stage()
    mats = vibiso.assemble(system)
    pairs = solve_eigenpairs(system)
    for f in np.geomspace(0.5, 5000.0, 40):
        w2 = (2 * np.pi * f) ** 2
        direct = np.linalg.solve(mats.stiffness - w2 * mats.mass, np.eye(system.ndof))
        modal = (pairs.shapes / (pairs.eigenvalues - w2)) @ pairs.shapes.T
        assert np.abs(modal - direct).max() <= 1e-9 * np.abs(direct).max(), f


def test_light_mass_between_two_springs_closed_form():
    """Figure 4b with a 0.1 kg intermediate mass under a 10 t body: the z modes
    of ``[[k1, -k1], [-k1, k1 + k2]]`` against ``diag(m0, m1)``."""
    m0, m1, k1, k2 = 1e4, 0.1, 1e7, 1e7
    body = Body("m0", m0, [5e3, 5e3, 5e3])
    upper = [k1, 1e5, 1e5, 1e3, 1e3, 1e3]
    mass, up, low = vibiso.two_stage_isolator("I", "m0", [0, 0, 0], upper, mass=m1,
                                              inertia=[1.7e-6] * 3)
    system = vibiso.System((body, mass), (up, low))
    a, b, c = m0 * m1, -(k1 * m1 + (k1 + k2) * m0), k1 * k2
    small = _stable_small_root(a, b, c)
    big = c / (a * small)
    modes = vibiso.solve_modes(system)
    assert modes.method == "dense square-root"
    z = [k for k in range(len(modes)) if modes.kinetic_energy[[2, 8], k].sum() > 0.999]
    np.testing.assert_allclose((2 * np.pi * modes.frequencies_hz[z]) ** 2, [small, big],
                               rtol=1e-10)
    assert np.sqrt(small) / (2 * np.pi) == pytest.approx(3.56, abs=0.01)


def _soft_on_stiff(arm=(0.0, 0.0, 0.0)):
    """A 248.3 kg machine on 1 N/m springs on a block held by 1e12 N/m ones."""
    block = Body("block", 1000.0, [100.0, 120.0, 140.0])
    machine = Body("machine", 248.3, [10.0, 12.0, 14.0])
    hold = Isolator("hold", "block", [0, 0, 0], [1e12] * 3 + [1e12] * 3)
    soft = Isolator("soft", "machine", list(arm), [1.0, 1.0, 1.0, 1.0, 1.0, 1.0],
                    body_b="block")
    return vibiso.System((block, machine), (hold, soft))


def test_stiffness_from_1_to_1e12_keeps_its_0_0101_hz_mode():
    """Each direction is its own two-mass chain (both CoGs and springs at the origin)."""
    system = _soft_on_stiff()
    assert not has_rigid_body_modes(system)
    modes = vibiso.solve_modes(system)
    assert modes.nrigid == 0
    expected = []
    for m_block, m_machine in [(1000.0, 248.3)] * 3 + list(zip([100.0, 120.0, 140.0],
                                                               [10.0, 12.0, 14.0])):
        k1, k2 = 1e12, 1.0
        a, b, c = m_block * m_machine, -(k2 * m_block + (k1 + k2) * m_machine), k1 * k2
        small = _stable_small_root(a, b, c)
        expected += [small, c / (a * small)]
    np.testing.assert_allclose((2 * np.pi * modes.frequencies_hz) ** 2, sorted(expected),
                               rtol=1e-10)
    assert modes.frequencies_hz[0] == pytest.approx(0.0101, abs=5e-5)
    vibiso.solve_static(system)  # solves: the stiffness is not singular


def test_stiffness_from_1_to_1e12_with_lever_arms_against_inverse_iteration():
    system = _soft_on_stiff(arm=(0.4, -0.3, 0.2))
    modes = vibiso.solve_modes(system)
    assert modes.nrigid == 0 and modes.frequencies_hz[0] > 0.005
    for k in range(6):
        lam = (2 * np.pi * modes.frequencies_hz[k]) ** 2
        reference = _inverse_iteration(system, lam * (1 - 1e-3), modes.shapes[:, k])
        assert lam == pytest.approx(reference, rel=1e-9)


def test_paper_examples_have_no_rigid_body_modes(paper_system):
    assert not has_rigid_body_modes(paper_system)
    assert rigid_body_modes(paper_system).shape == (paper_system.ndof, 0)


# --- true rigid-body modes ------------------------------------------------------------------

def _free_body():
    return vibiso.System((Body("m", 2.0, [1.0, 2.0, 3.0], [0.1, 0.2, 0.3]),), ())


def _on_one_axial_spring():
    body = Body("m", 2.0, [1.0, 1.5, 2.0])
    return vibiso.System((body,), (Isolator("k", "m", [0.5, 0, 0], [1e4, 0, 0, 0, 0, 0]),))


def _pair_not_grounded():
    a, b = Body("a", 2.0, [1, 1, 1]), Body("b", 3.0, [1, 2, 1], [1, 0, 0])
    return vibiso.System((a, b), (Isolator("k", "a", [0.5, 0, 0], [1e4] * 6, body_b="b"),))


def _chain(second=(1e4,) * 6):
    a, b = Body("a", 2.0, [1, 1, 1]), Body("b", 3.0, [1, 2, 1], [1, 0, 0])
    return vibiso.System((a, b), (Isolator("g", "a", [0, 0, 0], [1e5] * 6),
                                  Isolator("k", "b", [0.5, 0, 0], list(second), body_b="a")))


@pytest.mark.parametrize("build, count", [(_free_body, 6), (_on_one_axial_spring, 5),
                                          (_pair_not_grounded, 6), (_chain, 0),
                                          (lambda: _chain([1e4, 0, 0, 0, 0, 0]), 5)],
                         ids=["free body", "one axial spring", "pair not grounded",
                              "grounded chain", "chain with an axial link"])
@pytest.mark.parametrize("dense_group_dofs", [600, 6], ids=["dense", "sparse"])
def test_rigid_body_modes_are_found(build, count, dense_group_dofs, monkeypatch):
    monkeypatch.setattr(rigid, "DENSE_GROUP_DOFS", dense_group_dofs)
    system = build()
    basis = rigid_body_modes(system)
    assert basis.shape == (system.ndof, count)
    assert has_rigid_body_modes(system) == (count > 0)
    mats = vibiso.assemble(system)
    np.testing.assert_allclose(basis.T @ mats.mass @ basis, np.eye(count), atol=1e-12)
    # they meet no stiffness: K Z = 0 on the scale of K
    assert np.abs(mats.stiffness @ basis).max(initial=0) <= 1e-12 * np.abs(mats.stiffness).max()
    # and they are all of K's null space (an independent dense check on these small models)
    values = scipy.linalg.eigvalsh(mats.stiffness, mats.mass) if system.isolators else \
        np.zeros(system.ndof)
    assert np.sum(np.abs(values) <= 1e-9 * np.abs(values).max(initial=1.0)) == count


def test_rigid_modes_warn_and_the_elastic_mode_keeps_its_closed_form():
    """On one axial spring at arm r along x: 5 free motions, and the bounce-pitch
    mode at ``k (1/m + r^2 / Iyy)``."""
    system = _on_one_axial_spring()
    with pytest.warns(vibiso.RigidBodyModeWarning, match=r'5 rigid-body .* body "m" '
                                                         r"\(5 motions"):
        modes = vibiso.solve_modes(system)
    assert modes.nrigid == 5
    np.testing.assert_array_equal(modes.frequencies_hz[:5], 0.0)
    expected = np.sqrt(1e4 * (1 / 2.0 + 0.5**2 / 1.5)) / (2 * np.pi)
    assert modes.frequencies_hz[5] == pytest.approx(expected, rel=1e-12)
    with pytest.raises(vibiso.AnalysisError, match="rigid-body modes"):
        vibiso.solve_static(system)


def test_groups_say_which_bodies_move_and_how():
    motions = rigid_motions(_pair_not_grounded())
    (group,) = motions.groups
    assert group.bodies == ("a", "b") and not group.grounded and group.whole == 6
    assert "not joined to the ground" in motions.summary()
    chain = rigid_motions(_chain([1e4, 0, 0, 0, 0, 0]))
    assert chain.groups[0].count == 5 and chain.groups[0].whole == 0  # a mechanism


def test_separate_groups_are_tested_on_their_own_scale():
    """A free light body next to a stiffly held heavy one: 6 rigid modes, all on
    the light body, and the held body's modes keep their closed form."""
    heavy = Body("heavy", 1e5, [1e4, 1e4, 1e4])
    light = Body("light", 1e-3, [1e-8, 1e-8, 1e-8], [5.0, 0, 0])
    held = Isolator("k", "heavy", [0, 0, 0], [1e12] * 6)
    system = vibiso.System((heavy, light), (held,))
    basis = rigid_body_modes(system)
    assert basis.shape[1] == 6 and np.abs(basis[:6]).max() == 0
    with pytest.warns(vibiso.RigidBodyModeWarning, match='body "light"'):
        modes = vibiso.solve_modes(system)
    expected = sorted([np.sqrt(1e12 / 1e5)] * 3 + [np.sqrt(1e12 / 1e4)] * 3)
    np.testing.assert_allclose(2 * np.pi * modes.frequencies_hz[6:], expected, rtol=1e-12)


def test_stiffness_root_squares_to_the_stiffness(paper_system):
    root = stiffness_root(paper_system).toarray()
    stiffness = vibiso.assemble(paper_system).stiffness
    np.testing.assert_allclose(root.T @ root, stiffness, rtol=0,
                               atol=1e-13 * np.abs(stiffness).max())


def test_a_rotated_6x6_stiffness_with_a_zero_direction_is_free_there():
    """A full 6x6 matrix (turned axes) with no stiffness about one axis: rounding
    of the matrix does not hide the free rotation."""
    rotation = vibiso.isolator_axes(rotations_deg=[["x", 17.0], ["z", 31.0]])
    block = scipy.linalg.block_diag(rotation, rotation)
    local = block @ np.diag([3e6, 2e6, 1e6, 4e3, 5e3, 0.0]) @ block.T
    body = Body("m", 10.0, [1.0, 1.0, 1.0])
    iso = Isolator("k", "m", [0, 0, 0], local)
    basis = rigid_body_modes(vibiso.System((body,), (iso,)))
    assert basis.shape[1] == 1
    free = basis[3:, 0] / np.linalg.norm(basis[3:, 0])
    direction = iso.axes @ block[3:, 3:][:, 2]  # the local axis with no stiffness, global
    assert abs(free @ direction) == pytest.approx(1.0, rel=1e-12)


def test_light_two_stage_default_frf_is_the_direct_solve():
    """Issue 9's done-when: the default (modal) path agrees with the direct solve to 1e-9."""
    system = _light_two_stage()
    freq = np.geomspace(0.5, 5000.0, 200)
    loads = ["machine.Fx", "machine.Fz", "machine.My", "I1.mass.Fz"]
    auto = vibiso.frf(system, freq, loads, list(system.dof_labels))
    direct = vibiso.frf(system, freq, loads, list(system.dof_labels), method="direct")
    error = np.abs(auto.values - direct.values).max(axis=(1, 2))
    assert np.all(error <= 1e-9 * np.abs(direct.values).max(axis=(1, 2)))
