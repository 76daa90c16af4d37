"""modes(): its arguments are checked, it says which solver ran, and the
descriptions are built only when asked for (issues 8 and 9)."""

import numpy as np
import pytest
import scipy.linalg

import vibiso
from vibiso.engine.describe import describe_mode


@pytest.mark.parametrize("n", [0, -1, 7, 100])
def test_a_count_outside_1_to_ndof_is_refused(single_stage, n):
    with pytest.raises(vibiso.AnalysisError, match=rf"n must be 1 to 6 .*got {n}"):
        vibiso.solve_modes(single_stage, n=n)


@pytest.mark.parametrize("n", [2.5, "3", True])
def test_a_count_that_is_not_a_whole_number_is_refused(single_stage, n):
    with pytest.raises(vibiso.AnalysisError, match="n must be a whole number of modes"):
        vibiso.solve_modes(single_stage, n=n)


@pytest.mark.parametrize("n", [1, 5, 6])
def test_n_gives_exactly_n_modes_the_lowest_ones(single_stage, n):
    mats = vibiso.assemble(single_stage)
    reference = np.sqrt(scipy.linalg.eigvalsh(mats.stiffness, mats.mass)) / (2 * np.pi)
    modes = vibiso.solve_modes(single_stage, n=n)
    assert len(modes) == n and modes.shapes.shape == (6, n)
    np.testing.assert_allclose(modes.frequencies_hz, reference[:n], rtol=1e-10)


@pytest.mark.parametrize("fmax", [-1, float("nan"), float("inf"), "high"])
def test_a_bad_fmax_is_refused_by_name(single_stage, fmax):
    with pytest.raises(vibiso.AnalysisError, match="fmax must be a"):
        vibiso.solve_modes(single_stage, fmax=fmax)


def test_fmax_above_every_mode_gives_all_of_them(single_stage, two_stage):
    for system in (single_stage, two_stage):
        mats = vibiso.assemble(system)
        reference = np.sqrt(scipy.linalg.eigvalsh(mats.stiffness, mats.mass)) / (2 * np.pi)
        modes = vibiso.solve_modes(system, fmax=1e9)
        assert len(modes) == system.ndof
        np.testing.assert_allclose(modes.frequencies_hz, reference, rtol=1e-10)


def test_method_says_which_solver_ran(two_stage):
    assert vibiso.solve_modes(two_stage).method == "dense"
    assert vibiso.solve_modes(two_stage, n=5).method == "sparse shift-invert"


def test_unknown_body_in_shape_names_it_and_lists_the_bodies(rafted):
    modes = vibiso.solve_modes(rafted)
    with pytest.raises(vibiso.AnalysisError,
                       match=r"unknown body 'rafts' \(did you mean \"raft\"\?\); "
                             r'the bodies are "machine", "raft"'):
        modes.shape(0, "rafts")
    np.testing.assert_array_equal(modes.shape(0, "raft"), modes.shapes[6:12, 0])


def test_descriptions_are_built_on_first_use_and_match_describe_mode(two_stage):
    modes = vibiso.solve_modes(two_stage)
    assert "descriptions" not in vars(modes)
    text = modes.descriptions
    assert "descriptions" in vars(modes) and modes.descriptions is text
    assert text == tuple(describe_mode(two_stage, modes.kinetic_energy[:, k],
                                       modes.body_energy[:, k]) for k in range(len(modes)))


def test_sparse_path_returns_the_exact_rigid_modes_first():
    """Two bodies joined to each other only: the sparse solver's lowest 8 modes are
    the 6 rigid ones (exactly 0 Hz) and the 2 lowest of a dense scipy solution."""
    a = vibiso.RigidBody("a", 2.0, [1.0, 1.2, 1.4])
    b = vibiso.RigidBody("b", 3.0, [1.0, 2.0, 1.5], [1.0, 0.2, 0.0])
    link = vibiso.Isolator("k", "a", [0.5, 0.1, 0.0], [1e4, 2e4, 3e4, 1e2, 2e2, 3e2],
                           body_b="b")
    system = vibiso.System((a, b), (link,))
    mats = vibiso.assemble(system)
    reference = np.sqrt(np.abs(scipy.linalg.eigvalsh(mats.stiffness, mats.mass))) / (2 * np.pi)
    with pytest.warns(vibiso.RigidBodyModeWarning, match="6 rigid-body"):
        modes = vibiso.solve_modes(system, n=8)
    assert modes.method == "sparse shift-invert" and modes.nrigid == 6
    np.testing.assert_array_equal(modes.frequencies_hz[:6], 0.0)
    np.testing.assert_allclose(modes.frequencies_hz[6:], reference[6:8], rtol=1e-10)
    np.testing.assert_allclose(modes.shapes.T @ mats.mass @ modes.shapes, np.eye(8), atol=1e-10)
