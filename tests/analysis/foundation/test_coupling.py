"""Flexible foundations and insertion loss, each against an independent reference:
the rigid-foundation solver, closed forms of springs in series, the foundation
modelled as a body instead, the power balance, a hand computation and file
round trips."""

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import vibiso
from tests.strategies import log_uniform, off_resonance_frequencies, systems
from vibiso.analysis.foundation import (
    dynamic_stiffness_at,
    plate_foundation,
    receptance_at,
    springs_foundation,
)
from vibiso.analysis.foundation.coupling import foundation_response
from vibiso.analysis.foundation.insertion import (
    bolted_response,
    insertion_loss,
    rigid_insertion_loss,
)
from vibiso.analysis.foundation.plate import plate_point_mobility
from vibiso.engine.elements import element_map, element_stiffness
from vibiso.errors import AnalysisError, ModelError
from vibiso.io.foundation_csv import read_foundation_csv
from vibiso.io.foundation_uff import read_foundation_uff
from vibiso.model.foundation import Foundation
from vibiso.model.geometry import block_rotation, point_transfer

ROOT = Path(__file__).resolve().parents[3]
FREQ = np.array([0.5, 2.0, 4.5, 9.0, 30.0, 120.0])


def _grounded(system):
    return [iso.name for iso in system.isolators if iso.grounded]


def _damped(system, eta=0.1, c=2e3):
    """The system with a loss factor and viscous damping on every isolator."""
    isolators = [dataclasses.replace(iso, loss_factor=eta, damping=[c, c / 2, c / 3, 0, 0, 0])
                 for iso in system.isolators]
    return dataclasses.replace(system, isolators=tuple(isolators))


# --- the rigid limit and closed forms ---------------------------------------

@pytest.mark.parametrize("dofs", [3, 6])
def test_stiff_foundation_reproduces_rigid_transmitted_forces(paper_system, dofs):
    system = _damped(paper_system)
    biggest = max(np.abs(iso.stiffness).max() for iso in system.isolators)
    springs = springs_foundation(_grounded(system), [1e6 * biggest] * dofs, loss_factor=0.05)
    coupled = foundation_response(system, springs, FREQ, "machine.Fz")
    rigid = vibiso.transmitted_forces(system, FREQ, "machine.Fz")
    scale = np.abs(rigid.values[..., :dofs]).max(axis=(1, 2), keepdims=True)
    np.testing.assert_allclose(coupled.forces / scale, rigid.values[..., :dofs] / scale,
                               atol=1e-5, rtol=0)
    error = np.abs(coupled.forces - rigid.values[..., :dofs]).max() / np.abs(rigid.values).max()
    assert error < 1e-5


def test_results_converge_to_rigid_as_the_receptance_shrinks(rafted):
    """The error against the rigid foundation falls in proportion to the receptance."""
    rigid = vibiso.transmitted_forces(rafted, FREQ, "machine.Fz").values[..., :3]
    names = _grounded(rafted)
    biggest = max(np.abs(iso.stiffness).max() for iso in rafted.isolators)
    errors = []
    for ratio in (1e3, 1e4, 1e5):
        foundation = springs_foundation(names, [ratio * biggest] * 3, loss_factor=0.1)
        forces = foundation_response(rafted, foundation, FREQ, "machine.Fz").forces
        errors.append(np.abs(forces - rigid).max() / np.abs(rigid).max())
    np.testing.assert_allclose(np.array(errors[:-1]) / errors[1:], 10.0, rtol=0.05)


def test_zero_receptance_is_exactly_the_rigid_foundation(two_stage):
    names = _grounded(two_stage)
    zero = Foundation(points=names, dofs=3, frequencies_hz=[0.1, 200.0],
                      receptance=np.zeros((2, 3 * len(names), 3 * len(names))))
    coupled = foundation_response(two_stage, zero, FREQ, {"machine.Fy": 1.0, "machine.Mz": 2j})
    rigid = vibiso.transmitted_forces(two_stage, FREQ, {"machine.Fy": 1.0, "machine.Mz": 2j})
    np.testing.assert_allclose(coupled.forces, rigid.values[..., :3], rtol=1e-10,
                               atol=1e-12 * np.abs(rigid.values).max())
    assert np.all(coupled.total_power == 0)


M, K, ETA, KF, ETA_F = 500.0, 2e6, 0.08, 5e6, 0.2


def _one_mass():
    body = vibiso.RigidBody("machine", M, [20.0, 30.0, 40.0])
    iso = vibiso.Isolator("I1", "machine", [0, 0, 0], [K, 1e6, 1e6, 1e4, 1e4, 1e4],
                          loss_factor=ETA)
    return vibiso.System((body,), (iso,))


def test_one_mass_on_two_springs_in_series():
    """m on k(1 + i eta) on k_f(1 + i eta_f): the series spring k k_f / (k + k_f)."""
    system = _one_mass()
    foundation = springs_foundation(["I1"], [1e7, 1e7, KF], loss_factor=ETA_F)
    result = foundation_response(system, foundation, FREQ, "machine.Fz")
    w = 2 * np.pi * FREQ
    k, kf = K * (1 + 1j * ETA), KF * (1 + 1j * ETA_F)
    series = k * kf / (k + kf)
    x = 1 / (series - w**2 * M)
    force = series * x
    u = force / kf
    power = 0.5 * np.real(force * np.conj(1j * w * u))
    np.testing.assert_allclose(result.displacements[:, 2], x, rtol=1e-12)
    np.testing.assert_allclose(result.component("Fz")[:, 0], force, rtol=1e-12)
    np.testing.assert_allclose(result.velocities[:, 0, 2], 1j * w * u, rtol=1e-12)
    np.testing.assert_allclose(result.total_power, power, rtol=1e-12)
    np.testing.assert_allclose(result.forces[:, 0, :2], 0, atol=1e-20)


def test_one_mass_insertion_losses_are_the_closed_forms():
    system = _one_mass()
    foundation = springs_foundation(["I1"], [1e7, 1e7, KF], loss_factor=ETA_F)
    w = 2 * np.pi * FREQ
    k, kf = K * (1 + 1j * ETA), KF * (1 + 1j * ETA_F)
    series = k * kf / (k + kf)
    isolated = series / (series - w**2 * M)
    bolted = kf / (kf - w**2 * M)
    for measure in ("power", "force", "velocity"):
        il = insertion_loss(system, foundation, FREQ, "machine.Fz", measure=measure)
        np.testing.assert_allclose(il.values_db, 20 * np.log10(np.abs(bolted / isolated)),
                                   rtol=1e-10)
    # rigid foundation: 1 / transmissibility
    rigid = rigid_insertion_loss(system, FREQ, "machine.Fz")
    np.testing.assert_allclose(rigid.values_db, 20 * np.log10(np.abs((k - w**2 * M) / k)),
                               rtol=1e-10)


def test_bolted_machine_on_rigid_foundation_passes_the_load_resultant(single_stage):
    names = _grounded(single_stage)
    rigid = Foundation(points=names, dofs=3, frequencies_hz=[0.0, 200.0],
                       receptance=np.zeros((2, 3 * len(names), 3 * len(names))))
    load = {"machine.Fx": 1.0, "machine.Fz": 2.0}
    bolted = bolted_response(single_stage, rigid, FREQ, load)
    np.testing.assert_allclose(bolted.forces.sum(axis=1), np.tile([1.0, 0.0, 2.0], (6, 1)),
                               atol=1e-12)
    assert np.all(bolted.displacements == 0)


# --- a second method: the foundation as a body -------------------------------

@pytest.mark.parametrize("formulation", ["paper", "bushing"])
def test_block_on_springs_as_receptance_equals_block_as_body(formulation):
    """Machine on four mounts on a block on springs: the block as a body in the
    model, or as the 6-DOF receptance of the block at the four points (the
    mounts' two ends apart, so the ground end's motion is where it matters)."""
    machine = vibiso.RigidBody("machine", 800.0, [60.0, 90.0, 110.0], cog=[0.1, 0.0, 0.5])
    block = vibiso.RigidBody("block", 3000.0, [400.0, 700.0, 900.0], cog=[0.0, 0.05, -0.3])
    corners = np.array([[0.6, 0.4, 0.0], [0.6, -0.4, 0.0], [-0.6, 0.4, 0.0], [-0.6, -0.4, 0.0]])
    mount = dict(stiffness=[1e6, 4e5, 5e5, 2e3, 3e3, 4e3], loss_factor=0.1)
    up, down = np.array([0.0, 0.0, 0.1]), np.array([0.0, 0.0, -0.6])  # from each corner
    upper = [vibiso.Isolator(f"U{n}", "machine", p + up, body_b="block", point_b=p,
                             axes=vibiso.isolator_axes(rotations_deg=[["x", 10.0 * n]]),
                             formulation=formulation, **mount)
             for n, p in enumerate(corners)]
    lower = [vibiso.Isolator(f"L{n}", "block", p + down,
                             stiffness=[2e7, 8e6, 9e6, 0, 0, 0], loss_factor=0.3)
             for n, p in enumerate(corners)]
    whole = vibiso.System((machine, block), (*upper, *lower))
    block_only = vibiso.System((block,), tuple(lower))
    loads = [f"block.{name}" for name in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")]
    dofs = [f"block.{name}" for name in ("x", "y", "z", "rx", "ry", "rz")]
    h = vibiso.frf(block_only, FREQ, loads, dofs).values  # (nfreq, 6, 6) at the block's CoG
    transfer = np.vstack([point_transfer(p - block.cog) for p in corners])
    receptance = transfer @ h @ transfer.T
    on_top = vibiso.System((machine,), tuple(
        dataclasses.replace(iso, body_b=vibiso.GROUND) for iso in upper))
    foundation = Foundation(points=[f"U{n}" for n in range(4)], dofs=6, frequencies_hz=FREQ,
                            receptance=receptance)
    load = {"machine.Fz": 1.0, "machine.My": 0.3, "machine.Fx": 0.2j}
    coupled = foundation_response(on_top, foundation, FREQ, load)
    reference = vibiso.frf(whole, FREQ, list(load),
                           whole.dof_labels).values @ np.array(list(load.values()))
    np.testing.assert_allclose(coupled.displacements, reference[:, :6], rtol=1e-9,
                               atol=1e-9 * np.abs(reference).max())
    block_points = np.einsum("pab,fb->fpa", transfer.reshape(4, 6, 6), reference[:, 6:])
    np.testing.assert_allclose(coupled.displacements_at_points, block_points, rtol=1e-9,
                               atol=1e-9 * np.abs(block_points).max())


# --- conservation ------------------------------------------------------------

def _dissipated(system, result):
    """Power dissipated in every isolator, from the element maps alone."""
    omega = 2 * np.pi * result.frequencies_hz
    q = result.displacements
    k = len(result.point_dofs)
    out = np.zeros(len(omega))
    for iso in system.isolators:
        emap = element_map(system, iso)
        d = q[:, emap.dofs] @ emap.local.T
        if iso.grounded:
            u = np.zeros((len(omega), 6), dtype=complex)
            u[:, :k] = result.displacements_at_points[:, result.points.index(iso.name)]
            d -= u @ block_rotation(iso.axes)  # to local axes: A^T u
        z = element_stiffness(iso, omega) + 1j * omega[:, None, None] * iso.damping
        force = np.einsum("fab,fb->fa", z, d)
        out += 0.5 * np.real(force * np.conj(1j * omega[:, None] * d)).sum(axis=1)
    return out


@pytest.mark.parametrize("foundation_kind", ["springs", "plate"])
def test_power_balance(paper_system, foundation_kind):
    """Power in at the load = power dissipated in the isolators + power into the foundation."""
    system = _damped(paper_system, eta=0.15, c=5e3)
    names = _grounded(system)
    points = np.array([system.isolators[[i.name for i in system.isolators].index(n)].point_b
                       for n in names])
    if foundation_kind == "springs":
        foundation = springs_foundation(names, [3e7, 2e7, 5e7], loss_factor=0.1)
    else:
        foundation = plate_foundation(names, 0.012, 210e9, 7850.0, positions=points,
                                               coupled=True)
    load = {"machine.Fz": 1.0, "machine.Mx": 0.4 - 0.2j, "machine.Fy": 0.3}
    result = foundation_response(system, foundation, FREQ, load)
    vector = sum(a * vibiso.analysis.response.load_vector(system, l) for l, a in load.items())
    velocity = 1j * 2 * np.pi * FREQ[:, None] * result.displacements
    power_in = 0.5 * np.real(vector[None] * np.conj(velocity)).sum(axis=1)
    np.testing.assert_allclose(result.input_power, power_in, rtol=1e-12)
    assert np.all(result.total_power > 0)
    np.testing.assert_allclose(_dissipated(system, result) + result.total_power, power_in,
                               rtol=1e-9)


@settings(max_examples=20, deadline=None)
@given(data=st.data())
def test_power_balance_on_random_models(data):
    """Random damped models on random lossy springs: the power balance holds."""
    system = data.draw(systems(damped=True))
    freq = data.draw(off_resonance_frequencies(system))
    names = _grounded(system)
    stiffness = data.draw(st.lists(log_uniform(1e4, 1e9), min_size=3, max_size=3))
    eta = data.draw(st.floats(0.01, 0.5))
    foundation = springs_foundation(names, stiffness, loss_factor=eta)
    load = {f"{system.bodies[0].name}.Fz": 1.0, f"{system.bodies[-1].name}.My": 0.5j}
    result = foundation_response(system, foundation, freq, load)
    np.testing.assert_allclose(_dissipated(system, result) + result.total_power,
                               result.input_power, rtol=1e-7)


# --- the infinite plate -----------------------------------------------------

def test_infinite_plate_point_mobility_steel_10_mm():
    """By hand: B = 210e9 * 0.01^3 / (12 * 0.91) = 19230.77 N m, m'' = 78.5 kg/m^2,
    Y = 1 / (8 sqrt(19230.77 * 78.5)) = 1 / (8 * 1228.66) = 1.01737e-4 m/(N s)."""
    assert plate_point_mobility(0.01, 210e9, 7850.0, 0.3) == pytest.approx(1.01737e-4, rel=1e-5)
    plate = plate_foundation(["I1", "I2"], 0.01, 210e9, 7850.0)
    r = receptance_at(plate, [10.0, 100.0])
    np.testing.assert_allclose(r[:, 2, 2] * 1j * 2 * np.pi * np.array([10.0, 100.0]),
                               1.01737e-4, rtol=1e-5)
    assert np.all(r[:, [0, 1, 3, 4], :] == 0) and np.all(r[:, 2, 5] == 0)


def test_infinite_plate_transfer_mobility():
    """Re of the transfer mobility is Y J0(k r) (Cremer & Heckl); it is reciprocal
    and tends to the point mobility as the points meet."""
    import scipy.special
    h, e, rho, nu = 0.01, 210e9, 7850.0, 0.3
    positions = [[0, 0, 0], [0.5, 0, 0.3], [1e-7, 0, 0]]
    plate = plate_foundation(["a", "b", "c"], h, e, rho, nu, positions=positions,
                                      coupled=True)
    freq = np.array([20.0, 200.0])
    w = 2 * np.pi * freq
    mobility = receptance_at(plate, freq)[:, 2::3, 2::3] * (1j * w)[:, None, None]
    y = plate_point_mobility(h, e, rho, nu)
    k = (w**2 * rho * h / (e * h**3 / (12 * (1 - nu**2)))) ** 0.25
    np.testing.assert_allclose(mobility[:, 0, 1].real, y * scipy.special.j0(k * 0.5), rtol=1e-12)
    np.testing.assert_allclose(mobility, np.swapaxes(mobility, 1, 2), rtol=1e-14)
    np.testing.assert_allclose(mobility[:, 0, 2], y, rtol=1e-5)


# --- files -------------------------------------------------------------------

def _matrix(freq):
    """A 2-point, 3-DOF mobility with coupling, (nfreq, 6, 6)."""
    base = np.array([[3, 0.2, 0.1, 0.5, 0, 0], [0.2, 2, 0, 0, 0.4, 0], [0.1, 0, 5, 0, 0, 1],
                     [0.5, 0, 0, 3, 0.1, 0], [0, 0.4, 0, 0.1, 2, 0], [0, 0, 1, 0, 0, 4]])
    return 1e-5 * base[None] * (1 + 0.3j * np.log(freq))[:, None, None]


def _write_csv(path, freq, values, labels):
    lines = ["frequency_hz,row,col,re,im"]
    for a, row in enumerate(labels):
        for b, col in enumerate(labels):
            if values[0, a, b] != 0:
                lines += [f"{float(f)!r},{row},{col},{float(v.real)!r},{float(v.imag)!r}"
                          for f, v in zip(freq, values[:, a, b])]
    path.write_text("\n".join(lines) + "\n")


LABELS = ["I1.x", "I1.y", "I1.z", "I2.x", "I2.y", "I2.z"]


def test_csv_reads_mobility_and_interpolates_linearly(tmp_path):
    freq = np.array([10.0, 20.0, 40.0])
    mobility = _matrix(freq)
    _write_csv(tmp_path / "f.csv", freq, mobility, LABELS)
    foundation = read_foundation_csv(tmp_path / "f.csv", kind="mobility")
    assert foundation.points == ("I1", "I2") and foundation.dofs == 3
    np.testing.assert_allclose(receptance_at(foundation, freq) * (2j * np.pi * freq)[:, None, None],
                               mobility, rtol=1e-15)
    receptance = mobility / (2j * np.pi * freq)[:, None, None]
    np.testing.assert_allclose(receptance_at(foundation, [15.0])[0],
                               (receptance[0] + receptance[1]) / 2, rtol=1e-14)
    with pytest.raises(AnalysisError, match=r"has data from 10 to 40 Hz; 1 of 2 .*5 Hz"):
        receptance_at(foundation, [5.0, 20.0])


def test_uff_round_trip_with_pyuff(tmp_path):
    pyuff = pytest.importorskip("pyuff")
    freq = np.linspace(5.0, 50.0, 10)
    mobility = _matrix(freq)
    nodes = {101: "I1", 202: "I2"}
    sets = []
    for a in range(6):
        for b in range(6):
            if mobility[0, a, b] == 0:
                continue
            # node 202's y is measured as -y: the sign must come back
            sign_a, sign_b = (-1 if a == 4 else 1), (-1 if b == 4 else 1)
            sets.append(pyuff.prepare_58(
                binary=0, func_type=4, rsp_node=[101, 202][a // 3], rsp_dir=sign_a * (a % 3 + 1),
                ref_node=[101, 202][b // 3], ref_dir=sign_b * (b % 3 + 1),
                ordinate_spec_data_type=11, orddenom_spec_data_type=13,
                abscissa_spec_data_type=18, x=freq, data=sign_a * sign_b * mobility[:, a, b],
                id1="foundation mobility"))
    pyuff.UFF(str(tmp_path / "f.uff")).write_sets(sets, mode="overwrite")
    foundation = read_foundation_uff(tmp_path / "f.uff", nodes)
    assert foundation.points == ("I1", "I2")
    np.testing.assert_allclose(receptance_at(foundation, freq) * (2j * np.pi * freq)[:, None, None],
                               mobility, rtol=1e-10)  # UFF ascii keeps ~12 digits
    # the same data as CSV gives the same foundation
    _write_csv(tmp_path / "f.csv", freq, mobility, LABELS)
    from_csv = read_foundation_csv(tmp_path / "f.csv", kind="mobility")
    np.testing.assert_allclose(from_csv.receptance, foundation.receptance, rtol=1e-10)
    with pytest.raises(ModelError, match="no type-58 set between the nodes 7"):
        read_foundation_uff(tmp_path / "f.uff", {7: "I1"})


def test_bad_uff_files_name_the_file_and_the_problem(tmp_path):
    pyuff = pytest.importorskip("pyuff")
    bad = tmp_path / "bad.uff"
    bad.write_text("    -1\n    58\nabc\n    -1\n")
    with pytest.raises(ModelError, match=re.escape(str(bad)) + ": not a readable UFF file"):
        read_foundation_uff(bad, {1: "I1"})

    def frf(node, direction, freq, spec=11):
        return pyuff.prepare_58(binary=0, func_type=4, rsp_node=node, rsp_dir=direction,
                                ref_node=node, ref_dir=direction, ordinate_spec_data_type=spec,
                                orddenom_spec_data_type=13, abscissa_spec_data_type=18, x=freq,
                                data=np.ones(len(freq)) * (1 + 1j), id1="x")
    freq = np.array([10.0, 20.0, 30.0])
    cases = [([frf(1, 3, freq), frf(2, 3, freq[:2])], r"entry I2\.z/I2\.z has 2 frequencies"),
             ([frf(1, 3, freq), frf(1, 4, freq)], r"a rotation \(rx\) is given but the "
                                                   r"foundation has 3 DOFs per point"),
             ([frf(1, 3, freq), frf(2, 3, freq, spec=12)], "the sets mix accelerance, mobility"),
             ([frf(1, 3, freq, spec=0)], "does not say whether it holds receptance")]
    for n, (sets, message) in enumerate(cases):
        path = tmp_path / f"case{n}.uff"
        pyuff.UFF(str(path)).write_sets(sets, mode="overwrite")
        with pytest.raises(ModelError, match=re.escape(str(path)) + ".*" + message):
            read_foundation_uff(path, {1: "I1", 2: "I2"}, dofs=3)


@pytest.mark.parametrize("edit, message", [
    (lambda t: t.replace("frequency_hz,row", "frequency,row"),
     r'columns must be frequency_hz, row, col, re, im \("frequency" \(did you mean "frequency_hz"'),
    (lambda t: "\n".join(l for l in t.splitlines() if not l.startswith("20.0,I1.x,I1.y")),
     r"entry I1\.x/I1\.y has 2 frequencies .*every entry needs the same frequencies"),
    (lambda t: t.replace("40.0,I1.x,I1.x", "15.0,I1.x,I1.x"),
     r"line 4: 15 Hz after 20 Hz for the same entry: the frequencies must increase"),
    (lambda t: "\n".join(l for l in t.splitlines() if ",I2.y,I2.y," not in l),
     r"no diagonal \(driving-point\) entry for I2\.y; give 0"),
    (lambda t: t.replace("I2.z", "I2.w"), r'"I2\.w" is not <point>\.<dof>'),
])
def test_bad_csv_files_name_the_file_and_the_problem(tmp_path, edit, message):
    freq = np.array([10.0, 20.0, 40.0])
    _write_csv(tmp_path / "f.csv", freq, _matrix(freq), LABELS)
    path = tmp_path / "bad.csv"
    path.write_text(edit((tmp_path / "f.csv").read_text()))
    with pytest.raises(ModelError, match=re.escape(str(path)) + ".*" + message):
        read_foundation_csv(path, kind="mobility")


# --- errors ------------------------------------------------------------------

def test_point_count_mismatch_is_a_model_error(single_stage):
    springs = springs_foundation(["I1", "I2", "I3"], [1e7] * 3)
    with pytest.raises(ModelError, match=r"foundation\.points: the foundation has 3 points and "
                                         r"the model 6 grounded isolators.*missing: I4, I5, I6"):
        foundation_response(single_stage, springs, FREQ, "machine.Fz")
    typo = springs_foundation(["I1", "I2", "I3", "I4", "I5", "I6x"], [1e7] * 3)
    with pytest.raises(ModelError, match=r'unknown: "I6x" \(did you mean "I6"\?\)'):
        foundation_response(single_stage, typo, FREQ, "machine.Fz")
    with pytest.raises(ModelError, match="expected 3 or 6 values, or 3 rows"):
        springs_foundation(["a", "b", "c"], np.ones((2, 3)))
    with pytest.raises(ModelError, match=r"receptance: expected shape \(2, 6, 6\)"):
        Foundation(points=["a", "b"], frequencies_hz=[1, 2], receptance=np.zeros((2, 6, 5)))


def test_positions_match_isolators_to_points(single_stage):
    points = np.array([iso.point_b for iso in single_stage.isolators])
    by_position = springs_foundation([f"P{n}" for n in range(6)], [2e7, 2e7, 4e7], 0.1,
                                     positions=points[::-1])
    by_name = springs_foundation(_grounded(single_stage)[::-1], [2e7, 2e7, 4e7], 0.1)
    a = foundation_response(single_stage, by_position, FREQ, "machine.Fz")
    b = foundation_response(single_stage, by_name, FREQ, "machine.Fz")
    np.testing.assert_allclose(a.forces, b.forces, rtol=1e-12)
    off = springs_foundation(["P"], [1e7] * 3, positions=[[5.0, 0, 0]])
    with pytest.raises(ModelError, match=r'isolator "I1" stands at .* no point of the foundation'):
        foundation_response(single_stage, off, FREQ, "machine.Fz")


def test_singular_and_undefined_cases_are_analysis_errors(single_stage):
    names = _grounded(single_stage)
    zero = Foundation(points=names, frequencies_hz=[1.0, 10.0],
                      receptance=np.zeros((2, 18, 18)))
    with pytest.raises(AnalysisError, match="receptance is singular"):
        dynamic_stiffness_at(zero, [5.0])
    plate = plate_foundation(names, 0.01, 210e9, 7850.0)
    with pytest.raises(AnalysisError, match="no static stiffness: its receptance at 0 Hz"):
        foundation_response(single_stage, plate, [0.0, 1.0], "machine.Fz")
    with pytest.raises(AnalysisError, match="the load has no resultant force"):
        rigid_insertion_loss(single_stage, FREQ, "machine.Mx")
    lossless = springs_foundation(names, [1e8] * 3)
    with pytest.raises(AnalysisError, match=r'absorbs no power .* measure="velocity"'):
        insertion_loss(single_stage, lossless, FREQ, "machine.Fz")
    with pytest.raises(AnalysisError, match='unknown measure "powr" \\(did you mean "power"'):
        insertion_loss(single_stage, lossless, FREQ, "machine.Fz", measure="powr")


def test_bolted_reference_needs_one_loaded_body(rafted):
    names = _grounded(rafted)
    springs = springs_foundation(names, [1e8] * 3, 0.1)
    with pytest.raises(AnalysisError, match="name the body that is bolted"):
        bolted_response(rafted, springs, FREQ, {"machine.Fz": 1.0, "raft.Fz": 1.0})
    with pytest.raises(AnalysisError, match='loads on raft have nowhere to go when only "machine"'):
        bolted_response(rafted, springs, FREQ, {"machine.Fz": 1.0, "raft.Fz": 1.0},
                        body="machine")


# --- the docs page ------------------------------------------------------------

def test_foundation_doc_example_runs_and_shows_its_numbers(monkeypatch):
    monkeypatch.chdir(ROOT)
    text = (ROOT / "docs" / "foundation.md").read_text()
    (block,) = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    ns: dict = {}
    exec(compile(block, "docs/foundation.md", "exec"), ns)
    quoted = {"[23.0, 0.48, 0.077] nW": (ns["power_nw"], [23.0, 0.48, 0.077], 0.01),
              "[-3.3, 4.3, 16.2] dB": (ns["deck_loss"].values_db, [-3.3, 4.3, 16.2], 0.05),
              "[12.2, 25.7, 38.1] dB": (ns["rigid_loss"].values_db, [12.2, 25.7, 38.1], 0.05)}
    for phrase, (computed, shown, slack) in quoted.items():
        assert phrase in text
        np.testing.assert_allclose(computed, shown, rtol=slack, atol=0.05)
    assert "worth 25.7 dB at 50 Hz" in text and "worth 4.3 dB" in text
    assert "2.54e-5 m/(N s)" in text
    assert plate_point_mobility(0.02, 210e9, 7850.0) == pytest.approx(2.54e-5, rel=2e-3)
    np.testing.assert_allclose(ns["on_deck"].input_power, ns["on_deck"].total_power, rtol=1e-9)


# --- the model file's [foundation] ------------------------------------------

def _with_foundation(table):
    import tomllib
    data = tomllib.loads((ROOT / "examples" / "paper_single_stage.toml").read_text())
    return {**data, "foundation": table}


def test_model_file_foundation_is_the_api_foundation(single_stage, tmp_path):
    from vibiso.io import load_foundation
    assert load_foundation(ROOT / "examples" / "paper_single_stage.toml") is None
    plate = load_foundation(_with_foundation({"type": "infinite_plate", "thickness": 0.02,
                                              "youngs_modulus": 210e9, "density": 7850.0,
                                              "coupled": True}))
    points = [iso.point_b for iso in single_stage.isolators]
    api = plate_foundation(_grounded(single_stage), 0.02, 210e9, 7850.0,
                                    positions=points, coupled=True)
    np.testing.assert_array_equal(receptance_at(plate, FREQ), receptance_at(api, FREQ))
    # a CSV file next to the model file
    freq = np.array([10.0, 20.0, 40.0])
    _write_csv(tmp_path / "deck.csv", freq, _matrix(freq), LABELS)
    model = (ROOT / "examples" / "paper_single_stage.toml").read_text()
    (tmp_path / "model.toml").write_text(
        model + '\n[foundation]\ntype = "csv"\nfile = "deck.csv"\nkind = "mobility"\n'
        'positions = { I1 = [1.0, 0.5, -0.95], I2 = [1.0, -0.5, -0.95] }\n')
    from_file = load_foundation(tmp_path / "model.toml")
    np.testing.assert_allclose(from_file.positions, points[:2])
    np.testing.assert_allclose(from_file.receptance,
                               read_foundation_csv(tmp_path / "deck.csv", "mobility").receptance)


@pytest.mark.parametrize("table, message", [
    ({"type": "springs", "stifness": [1e8] * 3}, r'foundation\.stifness: unknown key \(did you '
                                                  r'mean "stiffness"\?\)'),
    ({"type": "spring", "stiffness": [1e8] * 3}, r'foundation\.type: unknown type "spring" '
                                                 r'\(did you mean "springs"\?\)'),
    ({"type": "springs", "stiffness": [1e8] * 3, "thickness": 0.01},
     r'foundation\.thickness: not a key of type = "springs"'),
    ({"type": "infinite_plate", "thickness": 0.01, "density": 7850.0},
     r'foundation\.youngs_modulus: missing required key for type = "infinite_plate"'),
    ({"type": "uff", "file": "x.uff", "nodes": {"one": "I1"}},
     r"foundation\.nodes: node numbers must be whole numbers"),
])
def test_model_file_foundation_errors(table, message):
    from vibiso.io import load_foundation
    with pytest.raises(ModelError, match=message):
        load_foundation(_with_foundation(table))


def test_model_file_doc_lists_every_foundation_key():
    from vibiso.io.schema import FOUNDATION_ENTRIES
    text = (ROOT / "docs" / "model-file.md").read_text()
    assert "`[foundation]`" in text
    for key in {key for entry in FOUNDATION_ENTRIES.values() for key in entry.model_fields}:
        assert f"`{key}" in text, key
