"""Static loads: equilibrium, the lever rule, inclined mounts, and the flags."""

import numpy as np
import pytest

import vibiso
from vibiso.model.cases import LoadCase

G = 9.81


def test_vertical_mount_loads_sum_to_the_total_weight(paper_system):
    (gravity,) = vibiso.solve_static(paper_system)
    weight = paper_system.total_mass * G
    assert gravity.ground_reaction[2] == pytest.approx(-weight, rel=1e-12)
    assert gravity.applied[2] == pytest.approx(-weight, rel=1e-12)
    grounded = [iso for iso in paper_system.isolators if iso.grounded]
    vertical = sum(
        (iso.axes @ -gravity.isolator(iso.name).forces[:3])[2] for iso in grounded)
    assert vertical == pytest.approx(-weight, rel=1e-12)


def test_inclined_mounts_of_the_paper_carry_load_by_closed_form(single_stage):
    """By symmetry the machine only sinks: delta = W / (6 k_v), k_v = k_p cos^2 + k_r sin^2."""
    kp, kr, theta = 1e7, 2.5e6, np.radians(30)
    k_v = kp * np.cos(theta) ** 2 + kr * np.sin(theta) ** 2
    delta = 10000 * G / (6 * k_v)
    (gravity,) = vibiso.solve_static(single_stage)
    z = gravity.displacements[gravity.dof_labels.index("machine.z")]
    assert z == pytest.approx(-delta, rel=1e-12)
    for iso in gravity.isolators:
        assert iso.axial_load == pytest.approx(kp * delta * np.cos(theta), rel=1e-12)
        assert abs(iso.forces[2]) == pytest.approx(kr * delta * np.sin(theta), rel=1e-12)
        assert iso.translation == pytest.approx(delta, rel=1e-12)
        assert iso.flags == ()


def test_lever_rule_with_an_offset_cog():
    """Two vertical mounts at x = -a and +a under a CoG at x = c: (a -+ c) / 2a of the weight."""
    a, c, m, k = 1.0, 0.3, 800.0, 5e5
    body = vibiso.RigidBody("m", m, [50.0, 60.0, 70.0], cog=[c, 0, 0])
    weight = m * G
    # no rotational stiffness in the mounts, or the split is not the pure lever rule
    isolators = [vibiso.Isolator(f"I{n}", "m", [x, y, 0], [k, k, k, 0, 0, 0])
                 for n, (x, y) in enumerate([(-a, -1), (-a, 1), (a, -1), (a, 1)])]
    (gravity,) = vibiso.solve_static(vibiso.System((body,), tuple(isolators)))
    loads = [iso.axial_load for iso in gravity.isolators]
    expected_left = weight * (a - c) / (2 * a) / 2
    expected_right = weight * (a + c) / (2 * a) / 2
    assert loads == pytest.approx([expected_left] * 2 + [expected_right] * 2, rel=1e-10)


def test_two_stage_lower_spring_also_carries_the_intermediate_mass():
    m0, m1, k = 1000.0, 40.0, 1e6
    body = vibiso.RigidBody("m", m0, [80.0, 80.0, 80.0])
    parts = [vibiso.two_stage_isolator(f"I{n}", "m", [x, y, -0.3], [k, k, k, 1e4, 1e4, 1e4],
                                       mass=m1, inertia=[0.1, 0.1, 0.1])
             for n, (x, y) in enumerate([(-1, -1), (-1, 1), (1, -1), (1, 1)])]
    system = vibiso.System((body, *[p[0] for p in parts]),
                           tuple(s for p in parts for s in p[1:]))
    (gravity,) = vibiso.solve_static(system)
    for n in range(4):
        assert gravity.isolator(f"I{n}.upper").axial_load == pytest.approx(m0 * G / 4, rel=1e-10)
        assert gravity.isolator(f"I{n}.lower").axial_load == pytest.approx((m0 / 4 + m1) * G,
                                                                          rel=1e-10)


def test_load_cases_balance_force_and_moment(two_stage):
    """Coincident attachment points: the foundation balances force and moment exactly."""
    cases = [LoadCase("3 g lateral", [0, 3 * G, 0]), LoadCase("torque", loads={"machine.Mx": 2e3}),
             LoadCase("torque alone", loads={"machine.Mz": -5e2}, gravity=False)]
    system = vibiso.System(two_stage.bodies, two_stage.isolators, load_cases=cases)
    results = vibiso.solve_static(system)
    assert [r.case for r in results] == ["gravity", "3 g lateral", "torque", "torque alone"]
    for r in results:
        np.testing.assert_allclose(r.ground_reaction, r.applied, rtol=1e-10, atol=1e-6)
    weight = system.total_mass * G
    np.testing.assert_allclose(results[1].applied[:3], [0, 3 * weight, -weight], rtol=1e-12)
    np.testing.assert_allclose(results[2].applied[3], 2e3, rtol=1e-12)
    np.testing.assert_allclose(results[3].applied, [0, 0, 0, 0, 0, -5e2], atol=1e-9)


def test_flags_for_tension_overload_and_deflection(single_stage):
    rated = [vibiso.Isolator(iso.name, iso.body_a, iso.point_a, iso.stiffness, axes=iso.axes,
                             rated_load=17000.0, max_deflection=0.0021)
             for iso in single_stage.isolators]
    system = vibiso.System(single_stage.bodies, tuple(rated),
                           load_cases=[LoadCase("3 g lateral", [0, 3 * G, 0])])
    gravity, lateral = vibiso.solve_static(system)
    # gravity: 17,427 N each > 17,000 N rated; 2.01 mm < 2.1 mm
    assert all(iso.flags == ("overloaded: 1.743e+04 N > rated 1.7e+04 N",)
               for iso in gravity.isolators)
    tension = [iso for iso in lateral.isolators if iso.axial_load < 0]
    assert tension and all(iso.flags[0].startswith("in tension along p") for iso in tension)
    assert all(any(f.startswith("deflects") for f in iso.flags) for iso in lateral.isolators)


def test_a_model_without_equilibrium_is_an_error():
    free = vibiso.System((vibiso.RigidBody("m", 1.0, [1, 1, 1]),), ())
    with pytest.raises(vibiso.AnalysisError, match="no static equilibrium"):
        vibiso.solve_static(free)
