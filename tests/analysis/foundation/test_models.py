"""The foundation models' protocol, the coupling through the one solver dispatch
checked against a direct coupled solve, and the bolted machine on a receptance of
low rank checked against the closed form of one rigid body on springs (issue 9)."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import vibiso
from tests.strategies import off_resonance_frequencies, systems
from vibiso.analysis.foundation import (
    FoundationModel,
    InfinitePlate,
    MeasuredReceptance,
    Springs,
    bolted_response,
    foundation_response,
    insertion_loss,
    receptance_at,
    springs_foundation,
)
from vibiso.engine.elements import element_map, element_stiffness
from vibiso.errors import AnalysisError, ModelError
from vibiso.model.foundation import Foundation
from vibiso.model.geometry import block_rotation, point_transfer

FREQ = np.array([0.5, 2.0, 4.5, 9.0, 30.0, 120.0])


def _grounded(system):
    return [iso for iso in system.isolators if iso.grounded]


# --- the protocol -------------------------------------------------------------

def test_every_model_satisfies_the_protocol_and_the_container_delegates():
    models = [Springs(stiffness=[1e7, 2e7, 3e7], loss_factor=0.1, npoints=2),
              InfinitePlate(0.01, 210e9, 7850.0, 0.3, normal=(0, 0, 1), positions=None,
                            npoints=2),
              MeasuredReceptance([1.0, 10.0], np.ones((2, 6, 6)) * (1 + 1j), dofs=3)]
    for model in models:
        assert isinstance(model, FoundationModel)
        foundation = Foundation(points=["a", "b"], model=model)
        assert foundation.dofs == model.dofs == 3 and foundation.size == 6
        assert foundation.dof_labels == ("a.x", "a.y", "a.z", "b.x", "b.y", "b.z")
        np.testing.assert_array_equal(receptance_at(foundation, [5.0]),
                                      model.receptance_at([5.0]))
    # springs by hand: 1 / (k (1 + i eta))
    r = models[0].receptance_at([3.0])[0]
    np.testing.assert_allclose(np.diag(r), 1 / (np.tile([1e7, 2e7, 3e7], 2) * (1 + 0.1j)),
                               rtol=1e-15)
    with pytest.raises(ModelError, match=r"model: the model has 2 points of 3 DOFs, the "
                                         r"foundation 3 of 3"):
        Foundation(points=["a", "b", "c"], model=models[0])
    with pytest.raises(ModelError, match="model: expected a foundation model"):
        Foundation(points=["a"], model=object())


# --- the dual coupling against a direct coupled solve ---------------------------

def _direct_coupled(system, foundation, freq, load):
    """The primal coupled equations, assembled here from the element maps:
    ``[[Z_qq, Z_qu R], [Z_uq, I + Z_uu R]] [q; f] = [F; 0]``."""
    omega = 2 * np.pi * freq
    k, nc, ndof = foundation.dofs, foundation.size, system.ndof
    recept = receptance_at(foundation, freq)
    z_qq = vibiso.assemble(system).dynamic_stiffness(omega)
    z_qu = np.zeros((len(freq), ndof, nc), dtype=complex)
    z_uq = np.zeros((len(freq), nc, ndof), dtype=complex)
    z_uu = np.zeros((len(freq), nc, nc), dtype=complex)
    for iso in _grounded(system):
        emap = element_map(system, iso)
        g = -block_rotation(iso.axes).T[:, :k]  # paper formulation: the ground end at point_b
        z = element_stiffness(iso, omega) + 1j * omega[:, None, None] * iso.damping
        cols = k * foundation.points.index(iso.name) + np.arange(k)
        z_qu[:, emap.dofs[:, None], cols[None, :]] += emap.local.T @ z @ g
        z_uq[:, cols[:, None], emap.dofs[None, :]] += g.T @ z @ emap.local
        z_uu[:, cols[:, None], cols[None, :]] += g.T @ z @ g
    matrix = np.block([[z_qq, z_qu @ recept], [z_uq, np.eye(nc) + z_uu @ recept]])
    rhs = np.concatenate([load, np.zeros(nc)])
    x = np.linalg.solve(matrix, np.broadcast_to(rhs, (len(freq), ndof + nc))[..., None])[..., 0]
    return x[:, :ndof], x[:, ndof:]


@pytest.mark.slow
@settings(max_examples=15, deadline=None)
@given(data=st.data())
def test_dual_coupling_equals_the_direct_coupled_solve_on_random_models(data):
    """Random models on random (non-reciprocal, complex) receptance tables: the
    interface form through the dispatch gives the primal solve's q and f, on every
    solver path the model allows."""
    system = data.draw(systems(damped=True))
    freq = np.unique(data.draw(off_resonance_frequencies(system)))
    names = [iso.name for iso in _grounded(system)]
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    softest = 1 / max(np.abs(iso.stiffness).max() for iso in _grounded(system))
    scale = softest * 10 ** data.draw(st.floats(-3, 1))
    n = 3 * len(names)
    recept = scale * (rng.normal(size=(len(freq), n, n)) + 1j * rng.normal(size=(len(freq), n, n)))
    foundation = Foundation(points=names, dofs=3, frequencies_hz=freq, receptance=recept)
    load_labels = {f"{system.bodies[0].name}.Fz": 1.0, f"{system.bodies[-1].name}.My": 0.5j}
    load = sum(amp * vibiso.analysis.response.load_vector(system, label)
               for label, amp in load_labels.items())
    q_ref, f_ref = _direct_coupled(system, foundation, freq, load)
    methods = ["auto", "direct"]
    if any(b.intermediate_of is not None for b in system.bodies):
        methods.append("condensed")
    for method in methods:
        result = foundation_response(system, foundation, freq, load_labels, method=method)
        assert result.method == (method if method != "auto" else result.method)
        f = result.forces.reshape(len(freq), -1)
        np.testing.assert_allclose(result.displacements, q_ref, rtol=0,
                                   atol=1e-8 * np.abs(q_ref).max())
        np.testing.assert_allclose(f, f_ref, rtol=0, atol=1e-8 * np.abs(f_ref).max())


def test_the_method_is_reported(single_stage):
    springs = springs_foundation([i.name for i in _grounded(single_stage)], [1e8] * 3, 0.1)
    assert foundation_response(single_stage, springs, FREQ, "machine.Fz").method == "modal"
    direct = foundation_response(single_stage, springs, FREQ, "machine.Fz", method="direct")
    modal = foundation_response(single_stage, springs, FREQ, "machine.Fz")
    assert direct.method == "direct"
    np.testing.assert_allclose(direct.forces, modal.forces, rtol=0,
                               atol=1e-10 * np.abs(modal.forces).max())
    with pytest.raises(AnalysisError, match="unknown method"):
        foundation_response(single_stage, springs, FREQ, "machine.Fz", method="fast")


# --- the bolted machine on a receptance of low rank (issue 9) -------------------

MACHINE = vibiso.RigidBody("machine", 800.0, [60.0, 90.0, 110.0], cog=[0.1, 0.0, 0.5])
BLOCK = vibiso.RigidBody("block", 3000.0, [400.0, 700.0, 900.0], cog=[0.0, 0.05, -0.3])
CORNERS = np.array([[0.6, 0.4, 0.0], [0.6, -0.4, 0.0], [-0.6, 0.4, 0.0], [-0.6, -0.4, 0.0]])


def _springs_under(body_name):
    return tuple(vibiso.Isolator(f"L{n}", body_name, p + [0, 0, -0.6],
                                 stiffness=[2e7, 8e6, 9e6, 0, 0, 0], loss_factor=0.3)
                 for n, p in enumerate(CORNERS))


def _block_receptance(freq, dofs):
    """The rigid block on its springs, seen at the four corners: rank 6."""
    block_only = vibiso.System((BLOCK,), _springs_under("block"))
    names = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
    h = vibiso.frf(block_only, freq, [f"block.{n}" for n in names],
                       [f"block.{d}" for d in ("x", "y", "z", "rx", "ry", "rz")]).values
    transfer = np.vstack([point_transfer(p - BLOCK.cog)[:dofs] for p in CORNERS])
    return transfer @ h @ transfer.T


def _combined_body():
    """Machine and block as one rigid body: mass, CoG and inertia about it by hand."""
    mass = MACHINE.mass + BLOCK.mass
    cog = (MACHINE.mass * MACHINE.cog + BLOCK.mass * BLOCK.cog) / mass
    inertia = np.zeros((3, 3))
    for body in (MACHINE, BLOCK):
        r = body.cog - cog
        inertia += body.inertia + body.mass * (r @ r * np.eye(3) - np.outer(r, r))
    return vibiso.RigidBody("both", mass, inertia, cog=cog)


@pytest.mark.parametrize("dofs", [3, 6])
def test_bolted_machine_on_a_block_moves_as_one_rigid_body_with_it(dofs):
    """The receptance of a rigid block on springs at four points has rank 6, so the
    forces between a bolted machine and it are statically indeterminate; the
    motion and the power are not.  Reference: the combined rigid body on the
    block's springs, solved as a vibiso System of its own."""
    freq = np.concatenate([[0.0], FREQ])
    mounts = tuple(vibiso.Isolator(f"U{n}", "machine", p + [0, 0, 0.1], point_b=p,
                                   stiffness=[1e6, 4e5, 5e5, 2e3, 3e3, 4e3], loss_factor=0.1)
                   for n, p in enumerate(CORNERS))
    on_top = vibiso.System((MACHINE,), mounts)
    recept = _block_receptance(freq, dofs)
    assert np.linalg.matrix_rank(recept[3], tol=1e-9 * np.abs(recept[3]).max()) == 6
    foundation = Foundation(points=[f"U{n}" for n in range(4)], dofs=dofs,
                            frequencies_hz=freq, receptance=recept)
    load = {"machine.Fz": 1.0, "machine.My": 0.3, "machine.Fx": 0.2j}
    bolted = bolted_response(on_top, foundation, freq, load)

    both = _combined_body()
    combined = vibiso.System((both,), _springs_under("both"))
    applied = np.array([0.2j, 0, 1.0, 0, 0.3, 0])
    at_cog = point_transfer(MACHINE.cog - both.cog).T @ applied  # the load moved to the CoG
    names = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
    h = vibiso.frf(combined, freq, [f"both.{n}" for n in names],
                     [f"both.{d}" for d in ("x", "y", "z", "rx", "ry", "rz")]).values
    q_both = h @ at_cog
    q_machine = q_both @ point_transfer(MACHINE.cog - both.cog).T
    u = np.einsum("pab,fb->fpa", np.array([point_transfer(p - both.cog)[:dofs]
                                           for p in CORNERS]), q_both)
    scale = np.abs(q_machine).max()
    np.testing.assert_allclose(bolted.displacements, q_machine, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(bolted.displacements_at_points, u, rtol=0,
                               atol=1e-9 * np.abs(u).max())
    # the machine is lossless and rigid: all the power it takes goes into the block
    omega = 2 * np.pi * freq
    power = 0.5 * np.real(applied @ np.conj(1j * omega[:, None] * q_machine).T)
    np.testing.assert_allclose(bolted.total_power, power, rtol=1e-9,
                               atol=1e-12 * np.abs(power).max())
    np.testing.assert_allclose(bolted.input_power, power, rtol=1e-9,
                               atol=1e-12 * np.abs(power).max())
    # the forces on the block balance the machine: sum of T^T f = F + w^2 M q
    transfer = np.vstack([point_transfer(p - MACHINE.cog)[:dofs] for p in CORNERS])
    balance = bolted.forces.reshape(len(freq), -1) @ transfer
    expected = applied + omega[:, None] ** 2 * q_machine @ MACHINE.mass_matrix
    np.testing.assert_allclose(balance, expected, rtol=0, atol=1e-9)
    # and the insertion loss is defined: reference is the power above
    loss = insertion_loss(on_top, foundation, FREQ, load)
    np.testing.assert_allclose(loss.reference, power[1:], rtol=1e-9)
    isolated = foundation_response(on_top, foundation, FREQ, load).total_power
    np.testing.assert_allclose(loss.values_db, 10 * np.log10(power[1:] / isolated), rtol=1e-9)


def test_a_machine_free_to_turn_on_one_point_is_singular():
    """One 3-DOF point cannot hold a rotation of the bolted machine: a moment about
    it meets no stiffness at 0 Hz, and the minimum-norm solve must not hide that."""
    system = vibiso.System((MACHINE,), (vibiso.Isolator("I1", "machine", [0, 0, 0],
                                                        [1e6] * 3 + [1e4] * 3,
                                                        loss_factor=0.1),))
    springs = springs_foundation(["I1"], [1e7] * 3, 0.1)
    with pytest.raises(AnalysisError, match="the bolted machine's equations are singular"):
        bolted_response(system, springs, [0.0], {"machine.Mx": 1.0})


def test_one_table_warning_per_analysis(single_stage):
    """Tabled mounts outside their table: one FrequencyTableWarning per call, however
    many solves the coupling makes."""
    table = vibiso.model.frequency_table.FrequencyTable([5.0, 80.0], [1.0, 1.5], [0.05, 0.1])
    system = dataclasses.replace(single_stage, isolators=tuple(
        dataclasses.replace(iso, table=table) for iso in single_stage.isolators))
    springs = springs_foundation([i.name for i in _grounded(system)], [1e8] * 3, 0.1)
    for run in (lambda: foundation_response(system, springs, [1.0, 10.0, 200.0], "machine.Fz"),
                lambda: insertion_loss(system, springs, [1.0, 10.0, 200.0], "machine.Fz")):
        with pytest.warns(vibiso.errors.FrequencyTableWarning) as caught:
            run()
        assert len(caught) == 1, [str(w.message) for w in caught]


def test_no_private_name_crosses_a_foundation_module():
    """What two modules share is public in the lower one (issue 8)."""
    import ast
    from pathlib import Path
    src = Path(vibiso.__file__).parent
    files = [*(src / "analysis" / "foundation").glob("*.py"), *(src / "io").glob("*.py")]
    for path in files:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                private = [a.name for a in node.names if a.name.startswith("_")]
                assert not private, f"{path.name} imports {private} from {node.module}"
