"""Every solver path gives the direct solve's numbers (issue 5: 1e-9 relative)."""

import dataclasses

import numpy as np
import pytest
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

import vibiso
from tests.strategies import off_resonance_frequencies, systems
from vibiso.engine import solvers
from vibiso.engine.condensed import mount_groups, two_stage_plan
from vibiso.engine.plan import Plan
from vibiso.model.frequency_table import FrequencyTable

RTOL = 1e-9
# Shrinking these models takes minutes; a failure is reported as drawn.
PROPERTY = settings(max_examples=25, deadline=None,
                    phases=[Phase.explicit, Phase.reuse, Phase.generate])


def _close(actual, desired):
    """Norm-wise relative error at each frequency: max |a - d| <= RTOL max |d|.

    (Per curve it would be meaningless: a curve that is zero by symmetry is
    roundoff in every path.)"""
    axes = tuple(range(1, desired.ndim))
    error = np.abs(actual - desired).max(axis=axes)
    scale = np.abs(desired).max(axis=axes)
    assert np.all(error <= RTOL * scale), (error / scale).max()


def _all_loads(system):
    return [f"{b.name}.{load}" for b in system.bodies for load in ("Fx", "Fz", "My")]


def _compare(system, freq, method):
    loads = _all_loads(system)
    a = vibiso.frf(system, freq, loads, list(system.dof_labels), method=method)
    b = vibiso.frf(system, freq, loads, list(system.dof_labels), method="direct")
    assert a.method == method
    _close(a.values, b.values)
    if any(iso.grounded for iso in system.isolators):
        load = {label: 1.0 + 0.5j * n for n, label in enumerate(loads[:3])}
        ta = vibiso.transmitted_forces(system, freq, load, method=method)
        tb = vibiso.transmitted_forces(system, freq, load, method="direct")
        _close(ta.values, tb.values)


def _one_loss_factor(system, eta):
    return dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(i, loss_factor=eta, damping=np.zeros(6)) for i in system.isolators))


@PROPERTY
@given(systems(), st.floats(0.0, 0.3), st.data())
def test_modal_path_on_proportionally_damped_models(system, eta, data):
    system = _one_loss_factor(system, eta)
    assert solvers.choose_method(system) == "modal"
    _compare(system, data.draw(off_resonance_frequencies(system, count=4)), "modal")


@PROPERTY
@given(systems(damped=True), st.data())
def test_complex_modal_path_on_structurally_damped_models(system, data):
    system = dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(i, damping=np.zeros(6)) for i in system.isolators))
    if Plan(system).complex_basis is None:
        return  # repeated eigenvalues without an M-orthonormal basis: not this path
    freq = np.concatenate([[0.0], data.draw(off_resonance_frequencies(system, count=3))])
    _compare(system, freq, "complex-modal")


@PROPERTY
@given(systems(max_two_stage=3), st.data())
def test_condensed_path_on_any_model_with_tables(system, data):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    tabled = dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(i, table=FrequencyTable([1.0, 1e4], rng.uniform(0.5, 2, (2, 6)),
                                                    rng.uniform(0, 0.3, (2, 6))))
        for i in system.isolators))
    freq = data.draw(off_resonance_frequencies(system, count=3))
    freq = np.clip(freq, 1.0, 1e4)  # inside the tables
    _compare(tabled, freq, "condensed")


def test_the_paper_examples_choose_and_agree(two_stage, rafted):
    freq = np.geomspace(1, 1000, 97)
    p1 = _one_loss_factor(two_stage, 0.1)                     # benchmark P1
    assert solvers.choose_method(p1) == "modal"
    _compare(p1, freq, "modal")
    table = FrequencyTable([1.0, 30.0, 3000.0], [1.0, 1.3, 2.0], [0.05, 0.1, 0.2])
    tabled = dataclasses.replace(two_stage, isolators=tuple(
        dataclasses.replace(i, table=table) for i in two_stage.isolators))
    assert solvers.choose_method(tabled) == "condensed"      # 36 of 42 DOF are intermediate
    _compare(tabled, freq, "condensed")
    rafted_tabled = dataclasses.replace(rafted, isolators=tuple(
        dataclasses.replace(i, table=table) for i in rafted.isolators))
    assert solvers.choose_method(rafted_tabled) == "direct"  # no intermediate masses
    _compare(rafted_tabled, freq, "direct")
    mixed = dataclasses.replace(two_stage, isolators=tuple(
        dataclasses.replace(i, loss_factor=0.02 * (n % 5))
        for n, i in enumerate(two_stage.isolators)))
    method = solvers.choose_method(mixed)
    assert method in ("complex-modal", "condensed")
    _compare(mixed, np.concatenate([[0.0], freq]), method)


def test_results_say_which_path(two_stage):
    result = vibiso.transmitted_forces(_one_loss_factor(two_stage, 0.1), [10.0], "machine.Fz")
    assert result.method == "modal"
    assert vibiso.frf(two_stage, [1.0], ["machine.Fz"], ["machine.z"],
                      method="direct").method == "direct"
    with pytest.raises(vibiso.AnalysisError, match=r'unknown method "fast"'):
        vibiso.frf(two_stage, [1.0], ["machine.Fz"], ["machine.z"], method="fast")


def test_a_path_that_does_not_apply_is_refused(two_stage):
    table = FrequencyTable([1.0], [1.0], [0.1])
    tabled = dataclasses.replace(two_stage, isolators=tuple(
        dataclasses.replace(i, table=table) for i in two_stage.isolators))
    with pytest.raises(vibiso.AnalysisError, match="modal path needs"):
        vibiso.frf(tabled, [1.0], ["machine.Fz"], ["machine.z"], method="modal")


def test_chosen_isolators_only(two_stage):
    all_of_them = vibiso.transmitted_forces(two_stage, [5.0, 50.0], "machine.Fz")
    two = vibiso.transmitted_forces(two_stage, [5.0, 50.0], "machine.Fz",
                                       isolators=["I3.lower", "I1.lower"])
    assert two.isolators == ("I3.lower", "I1.lower")
    np.testing.assert_allclose(two.values[:, 0], all_of_them.values[:, 2], rtol=1e-12)
    with pytest.raises(vibiso.AnalysisError, match=r'unknown grounded isolator "I1.upper"'):
        vibiso.transmitted_forces(two_stage, [5.0], "machine.Fz", isolators=["I1.upper"])


def test_sparse_lowest_modes_are_the_dense_ones(paper_system):
    dense = vibiso.solve_modes(paper_system)
    sparse = vibiso.solve_modes(paper_system, n=5)
    np.testing.assert_allclose(sparse.frequencies_hz, dense.frequencies_hz[:5], rtol=1e-10)
    mass = vibiso.assemble(paper_system).mass
    np.testing.assert_allclose(sparse.shapes.T @ mass @ sparse.shapes, np.eye(5), atol=1e-10)
    # each sparse mode lies in the span of the dense modes of its frequency
    for k in range(5):
        same = np.isclose(dense.frequencies_hz, sparse.frequencies_hz[k], rtol=1e-8)
        basis = dense.shapes[:, same]
        residual = sparse.shapes[:, k] - basis @ (basis.T @ mass @ sparse.shapes[:, k])
        assert np.abs(residual).max() < 1e-8 * np.abs(sparse.shapes[:, k]).max()
    below = vibiso.solve_modes(paper_system, fmax=15.0).frequencies_hz
    np.testing.assert_allclose(below, dense.frequencies_hz[dense.frequencies_hz <= 15.0],
                               rtol=1e-10)


def test_condensation_by_mount_type_matches_direct():
    """Identical mounts between the same bodies are eliminated once per type."""
    machine = vibiso.RigidBody("machine", 2000.0, [300.0, 500.0, 600.0], [0, 0, 1.0])
    raft = vibiso.RigidBody("raft", 3000.0, [900.0, 1500.0, 2300.0], [0, 0, 0.2])
    table = FrequencyTable([1.0, 100.0, 1000.0], [1.0, 1.5, 2.0], [0.05, 0.1, 0.15])
    stiffness = [2e6, 6e5, 6e5, 1e3, 1e3, 1e3]
    parts = []
    for n, (x, y) in enumerate([(-0.8, -0.4), (-0.8, 0.4), (0.8, -0.4), (0.8, 0.4)]):
        parts.append(vibiso.two_stage_isolator(f"U{n}", "machine", [x, y, 0.5], stiffness,
                                               body_b="raft", mass=15.0, inertia=[0.1] * 3,
                                               table=table))
        parts.append(vibiso.two_stage_isolator(f"L{n}", "raft", [1.2 * x, 1.5 * y, 0.0],
                                               stiffness, mass=10.0, inertia=[0.1] * 3,
                                               table=table, lower_table=table))
    single = vibiso.Isolator("S", "raft", [0.0, 0.0, 0.0], stiffness, damping=[50.0] * 6)
    system = vibiso.System((machine, raft, *[p[0] for p in parts]),
                           (*[s for p in parts for s in p[1:]], single))
    assert solvers.choose_method(system) == "condensed"
    assert mount_groups(system, two_stage_plan(system))["count"] == 2
    _compare(system, np.geomspace(1.0, 1000.0, 23), "condensed")
    # loads on the ordinary bodies only, so the by-type elimination is the one used
    freq = np.geomspace(1.0, 1000.0, 17)
    loads = ["machine.Fz", "machine.My", "raft.Fy"]
    by_type = vibiso.frf(system, freq, loads, list(system.dof_labels), method="condensed")
    _close(by_type.values, vibiso.frf(system, freq, loads, list(system.dof_labels),
                                      method="direct").values)


def test_the_summary_is_the_full_result_reduced(rafted):
    """Chunked reduced output equals reducing the full result."""
    from vibiso.analysis.response import transmitted_summary

    freq = np.geomspace(1, 300, 37)
    full = vibiso.transmitted_forces(rafted, freq, "machine.Mx")
    summary = transmitted_summary(rafted, freq, "machine.Mx", about=[0.1, 0.0, -1.0], chunk=5)
    for n, name in enumerate(full.components):
        np.testing.assert_allclose(summary.summed_magnitude[:, n], full.summed_magnitude(name),
                                   rtol=1e-13)
    np.testing.assert_allclose(summary.resultant, full.resultant([0.1, 0.0, -1.0]), rtol=1e-13,
                               atol=1e-13 * np.abs(full.resultant()).max())
    assert summary.isolators == full.isolators and summary.method == full.method


@pytest.mark.parametrize("method", ["direct", "condensed", "sparse"])
def test_a_numerically_singular_solve_names_the_frequency(method):
    """Issue 9: stiffnesses spanning 1e20+ (a lever arm of 1e12 m) make LAPACK's LU fail;
    every path says so in an AnalysisError naming the frequency, not numpy's LinAlgError."""
    import tomllib

    from tests.conftest import EXAMPLES
    from vibiso.io.model_file import load_dict

    data = tomllib.loads((EXAMPLES / "genset_on_raft.toml").read_text())
    data["isolators"][1]["point_a"] = [1e12, -0.45, 0.25]
    system = load_dict(data, file="genset_on_raft.toml")
    name = system.bodies[0].name
    with pytest.raises(vibiso.AnalysisError, match=r"numerically singular at 0\.5 Hz"):
        vibiso.frf(system, [0.5, 7.0], [f"{name}.Fz"], [f"{name}.z"], method=method)
