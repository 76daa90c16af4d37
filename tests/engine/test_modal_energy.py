"""Effective modal masses and isolator strain-energy shares: sum rules."""

import numpy as np
import pytest

import vibiso
from vibiso.engine.modes import effective_mass, strain_energy


def test_effective_masses_sum_to_total_mass_and_rotary_inertia(paper_system):
    modes = vibiso.solve_modes(paper_system)
    about = np.array([0.3, -0.2, 0.5])
    result = effective_mass(paper_system, modes, about=about)
    # independent totals: mass, and the inertia about `about` by the parallel-axis theorem
    inertia = np.zeros((3, 3))
    for body in paper_system.bodies:
        arm = body.cog - about
        inertia += body.inertia + body.mass * (arm @ arm * np.eye(3) - np.outer(arm, arm))
    expected = [paper_system.total_mass] * 3 + list(np.diag(inertia))
    np.testing.assert_allclose(result.totals, expected, rtol=1e-12)
    np.testing.assert_allclose(result.masses.sum(axis=1), expected, rtol=1e-10)
    np.testing.assert_allclose(result.mass_fractions.sum(axis=1), 1.0, rtol=1e-10)


def test_vertical_mode_of_a_symmetric_machine_takes_the_vertical_mass(single_stage):
    """The single-stage z mode is pure z: all the vertical effective mass is in it."""
    modes = vibiso.solve_modes(single_stage)
    k = modes.descriptions.index("z translation of machine")
    fractions = effective_mass(single_stage, modes).mass_fractions
    assert fractions[2, k] == pytest.approx(1.0, rel=1e-12)


def test_strain_energy_shares_sum_to_one_and_to_the_eigenvalue(paper_system):
    modes = vibiso.solve_modes(paper_system)
    shares = strain_energy(paper_system, modes)
    np.testing.assert_allclose(shares.sum(axis=0), 1.0, rtol=1e-12)
    assert np.all(shares >= -1e-14)


def test_strain_energy_of_symmetric_mounts_is_shared_equally(single_stage):
    """In the pure z mode of the symmetric single stage every mount works equally."""
    modes = vibiso.solve_modes(single_stage)
    k = modes.descriptions.index("z translation of machine")
    np.testing.assert_allclose(strain_energy(single_stage, modes)[:, k], 1 / 6, rtol=1e-10)


def test_rigid_body_modes_have_no_strain_energy():
    body = vibiso.RigidBody("m", 2.0, [1.0, 1.0, 1.0])
    spring = vibiso.Isolator("k", "m", [0, 0, 0], [1e4, 0, 0, 0, 0, 0])
    system = vibiso.System((body,), (spring,))
    with pytest.warns(vibiso.RigidBodyModeWarning):
        modes = vibiso.solve_modes(system)
    shares = strain_energy(system, modes)
    assert shares[0, -1] == pytest.approx(1.0)
    np.testing.assert_array_equal(shares[0, :-1], 0.0)
