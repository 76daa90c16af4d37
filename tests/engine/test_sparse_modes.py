"""The sparse eigen-solution finds every copy of a repeated natural frequency: the count
below a shift is checked by Sylvester's law of inertia, and missing copies are found by a
deflated re-solve.  Reference: the dense solver, and dense eigenvalue counts."""

import numpy as np
import pytest
import scipy.linalg
import scipy.sparse

import vibiso
from vibiso.engine.assembly import assemble
from vibiso.engine.rigid import negative_eigenvalues


def _ring(count: int) -> vibiso.System:
    """A 5 t machine on ``count`` identical two-stage mounts in a ring: each intermediate
    mass has the same modes on its own, so they are ``count``-fold repeated."""
    machine = vibiso.RigidBody("machine", 5000.0, [1500.0, 2000.0, 2500.0], [0, 0, 0.5])
    bodies, springs = [machine], []
    k = 5000 * 9.81 / count / 0.004
    for n in range(count):
        angle = 2 * np.pi * n / count
        mass, upper, lower = vibiso.two_stage_isolator(
            f"I{n + 1}", "machine", [np.cos(angle), 0.6 * np.sin(angle), 0.0],
            [k, k / 3, k / 3, 1e3, 1e3, 1e3], mass=15.0, inertia=[0.1, 0.1, 0.15])
        bodies.append(mass)
        springs += [upper, lower]
    return vibiso.System(tuple(bodies), tuple(springs), name="ring")


@pytest.mark.slow
def test_every_copy_of_a_61_fold_frequency_is_found():
    system = _ring(61)
    dense = vibiso.solve_modes(system)
    sparse = vibiso.solve_modes(system, n=30)
    assert sparse.method == "sparse shift-invert" and dense.method.startswith("dense")
    np.testing.assert_allclose(sparse.frequencies_hz, dense.frequencies_hz[:30], rtol=1e-9)
    assert np.sum(np.isclose(sparse.frequencies_hz, 15.0439, rtol=1e-4)) == 24  # 6 + 24 = 30
    mats = assemble(system, sparse=True)
    mass, stiffness = mats.mass, mats.stiffness
    phi = sparse.shapes
    np.testing.assert_allclose(phi.T @ (mass @ phi), np.eye(30), atol=1e-8)
    omega2 = (2 * np.pi * sparse.frequencies_hz) ** 2
    residual = stiffness @ phi - (mass @ phi) * omega2
    assert np.abs(residual).max() <= 1e-7 * np.abs(stiffness @ phi).max()


@pytest.mark.slow
def test_a_frequency_limit_takes_the_whole_cluster():
    system = _ring(61)
    dense = vibiso.solve_modes(system).frequencies_hz
    sparse = vibiso.solve_modes(system, fmax=15.1).frequencies_hz
    np.testing.assert_allclose(sparse, dense[dense <= 15.1], rtol=1e-9)


def test_negative_eigenvalues_is_the_dense_count():
    """Sylvester's count of K - s M against the eigenvalues of the pencil, on a random
    SPD pencil at shifts between its eigenvalues."""
    rng = np.random.default_rng(4)
    a = rng.standard_normal((40, 40))
    k = a @ a.T + 40 * np.eye(40)
    b = rng.standard_normal((40, 40))
    m = b @ b.T / 40 + np.eye(40)
    values = scipy.linalg.eigh(k, m, eigvals_only=True)
    for s in (0.5 * values[0], 0.5 * (values[9] + values[10]), 2 * values[-1]):
        got = negative_eigenvalues(scipy.sparse.csc_matrix(k - s * m))
        assert got in (None, int(np.sum(values < s)))
    assert negative_eigenvalues(scipy.sparse.csc_matrix(k - 0.5 * (values[9] + values[10]) * m)
                                ) == 10
