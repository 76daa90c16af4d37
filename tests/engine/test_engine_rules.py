"""The engine's rules: resonance of undamped models, bad loads, one table warning per
analysis, the modal paths' high-frequency limit, the sparse path, the ground-side map,
one sign convention for isolator forces, and each result's ``method``."""

import dataclasses
import warnings
from pathlib import Path

import numpy as np
import pytest

import vibiso
from vibiso.analysis.excitation import load_response
from vibiso.engine import elements, solvers
from vibiso.errors import FrequencyTableWarning
from vibiso.model.frequency_table import FrequencyTable
from vibiso.model.geometry import point_transfer

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_an_undamped_model_driven_at_a_natural_frequency_is_refused_on_every_path():
    """Issue 9: the modal path gave NaN there and the direct solve a rounding-sized number."""
    system = vibiso.load(EXAMPLES / "paper_single_stage.toml")
    assert not any(iso.loss_factor or np.any(iso.damping) for iso in system.isolators)
    natural = vibiso.solve_modes(system).frequencies_hz
    for method in solvers.METHODS:
        with pytest.raises(vibiso.AnalysisError, match=r"undamped .* mode 6 .*infinite"):
            vibiso.frf(system, [natural[5]], ["machine.Fy"], ["machine.y"], method=method)
    # the repro: the printed natural frequency passed back
    with pytest.raises(vibiso.AnalysisError, match="mode 6"):
        vibiso.frf(system, [20.078349490401106], ["machine.Fy"], ["machine.y"])
    # with damping the same frequency is finite, and every path agrees
    damped = dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(i, loss_factor=0.05) for i in system.isolators))
    values = [vibiso.frf(damped, [natural[5]], ["machine.Fy"], ["machine.y"], method=m).values
              for m in ("modal", "direct", "sparse")]
    assert np.all(np.isfinite(values))
    np.testing.assert_allclose(values[0], values[1], rtol=1e-9)
    np.testing.assert_allclose(values[2], values[1], rtol=1e-9)


def test_non_finite_load_amplitudes_are_refused(single_stage):
    with pytest.raises(vibiso.AnalysisError, match=r'"machine\.Fz": the amplitude must be finite'):
        vibiso.transmitted_forces(single_stage, [10.0], {"machine.Fz": np.nan})
    with pytest.raises(vibiso.AnalysisError, match="must be finite"):
        solvers.solve(single_stage, np.array([10.0]),
                      np.full((single_stage.ndof, 1), np.inf), np.eye(single_stage.ndof))


def test_one_table_warning_per_analysis(rafted):
    """Issue 9: one transmitted_forces call on tabled isolators gave 20 warnings."""
    tables = [FrequencyTable([10.0, 100.0], [1.0, 1.5], [0.1, 0.2]) for _ in rafted.isolators]
    tabled = dataclasses.replace(rafted, isolators=tuple(
        dataclasses.replace(i, table=t) for i, t in zip(rafted.isolators, tables)))
    freq = np.geomspace(1.0, 1000.0, 50)
    for run in (lambda: vibiso.transmitted_forces(tabled, freq, "machine.Fz"),
                lambda: vibiso.frf(tabled, freq, ["machine.Fz"], ["machine.z"]),
                lambda: load_response(tabled, freq, np.eye(tabled.ndof)[:, 2])):
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            run()
        table_warnings = [w for w in seen if issubclass(w.category, FrequencyTableWarning)]
        assert len(table_warnings) == 1, [str(w.message) for w in seen]
        assert "of 50 frequencies are outside" in str(table_warnings[0].message)


def test_auto_leaves_the_modal_path_where_it_would_lose_digits(two_stage):
    """The modal sum's error grows as eps (f / f_1)^2 (1.5e-5 at 1 MHz here)."""
    freq = np.array([1e4, 1e5, 1e6])
    assert solvers.choose_method(two_stage) == "modal"
    assert solvers.choose_method(two_stage, freq) != "modal"
    auto = vibiso.transmitted_forces(two_stage, freq, "machine.Fz")
    direct = vibiso.transmitted_forces(two_stage, freq, "machine.Fz", method="direct")
    assert auto.method != "modal"
    error = np.abs(auto.values - direct.values).max(axis=(1, 2))
    assert np.all(error <= 1e-12 * np.abs(direct.values).max(axis=(1, 2)))


def _chain(count: int) -> vibiso.System:
    """``count`` 1 t blocks in a row, each on three ground mounts and tied to the next."""
    bodies, isolators = [], []
    for n in range(count):
        x = 2.0 * n
        bodies.append(vibiso.RigidBody(f"B{n}", 1000.0, [100.0, 120.0, 150.0], [x, 0.0, 0.5]))
        for k, (dx, dy) in enumerate([(-0.5, -0.4), (0.5, -0.4), (0.0, 0.4)]):
            isolators.append(vibiso.Isolator(f"G{n}.{k}", f"B{n}", [x + dx, dy, 0.0],
                                             [1e6, 4e5, 4e5, 0, 0, 0], loss_factor=0.1))
        if n:
            isolators.append(vibiso.Isolator(f"L{n}", f"B{n - 1}", [x - 1.0, 0.0, 0.5],
                                             [2e5, 2e5, 2e5, 0, 0, 0], body_b=f"B{n}",
                                             damping=[30.0] * 6))
    return vibiso.System(tuple(bodies), tuple(isolators))


@pytest.mark.slow
def test_large_models_without_two_stage_mounts_take_the_sparse_path():
    system = _chain(252)  # 1512 DOF
    assert system.ndof > solvers.SPARSE_LIMIT
    assert solvers.choose_method(system) == "sparse"
    freq = np.array([0.5, 3.0, 17.0])
    outputs = ["B0.z", "B100.x", "B251.ry"]
    sparse = vibiso.frf(system, freq, ["B0.Fz", "B100.Fx"], outputs)
    assert sparse.method == "sparse"
    direct = vibiso.frf(system, freq, ["B0.Fz", "B100.Fx"], outputs, method="direct")
    error = np.abs(sparse.values - direct.values).max(axis=(1, 2))
    assert np.all(error <= 1e-9 * np.abs(direct.values).max(axis=(1, 2)))


@pytest.mark.parametrize("formulation", ["paper", "bushing"])
def test_the_ground_map_sees_no_deflection_when_body_and_ground_move_together(formulation):
    """A rigid motion shared by the body and the ground leaves a bushing unstrained; the
    paper's element with point_a == point_b too."""
    rng = np.random.default_rng(3)
    body = vibiso.RigidBody("m", 10.0, [1.0, 2.0, 3.0], [0.1, 0.2, 0.7])
    axes = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    axes *= np.linalg.det(axes)
    point_b = [0.3, -0.2, 0.1] if formulation == "bushing" else None
    iso = vibiso.Isolator("I", "m", [0.3, -0.2, 0.0], [1e5] * 6, point_b=point_b, axes=axes,
                          formulation=formulation)
    system = vibiso.System((body,), (iso,))
    emap = elements.element_map(system, iso)
    for _ in range(3):
        u_ground = rng.normal(size=6)  # the ground's motion at point_b
        q_body = point_transfer(body.cog - iso.point_b) @ u_ground  # the same rigid motion
        d = emap.local @ q_body + elements.ground_map(iso) @ u_ground
        np.testing.assert_allclose(d, 0.0, atol=1e-13 * np.abs(u_ground).max())
    if formulation == "paper":  # minus the rotation to local axes (the paper's element)
        np.testing.assert_allclose(elements.ground_map(iso),
                                   -np.kron(np.eye(2), axes).T, atol=1e-15)


def test_static_and_dynamic_isolator_forces_share_one_sign(two_stage):
    """At 0 Hz the dynamic response to the weight is the static equilibrium: both give
    the force on body_a, and the foundation's reaction is its opposite."""
    (gravity,) = vibiso.solve_static(two_stage)
    weight = np.zeros(two_stage.ndof)
    for n, body in enumerate(two_stage.bodies):
        weight[6 * n:6 * n + 3] = body.mass * two_stage.gravity
    dynamic = load_response(two_stage, [0.0], weight)
    for k, name in enumerate(dynamic.isolators):
        np.testing.assert_allclose(dynamic.forces[0, k, :, 0].real,
                                   gravity.isolator(name).forces, rtol=1e-9, atol=1e-6)
        np.testing.assert_allclose(dynamic.deflections[0, k, :, 0].real,
                                   gravity.isolator(name).deflection, rtol=1e-9, atol=1e-15)
    # Newton: the forces on the foundation carry the whole weight
    assert dynamic.transmitted[0, :, 2, 0].real.sum() == pytest.approx(
        two_stage.total_mass * two_stage.gravity[2], rel=1e-12)


def test_every_result_says_which_path(two_stage):
    freq = np.array([5.0, 50.0])
    assert vibiso.solve_modes(two_stage).method == "dense"
    assert vibiso.solve_modes(two_stage, n=4).method == "sparse shift-invert"
    for method in ("direct", "modal", "sparse"):
        assert load_response(two_stage, freq, np.eye(two_stage.ndof)[:, 2],
                             method=method).method == method
