"""Decoupling tools against closed forms, published conditions and second methods.

Every reference here is derived in the test: the torque-roll axis from point
masses and from the inverse of a hand-written inertia tensor, the elastic
centre of an inclined pair from a planar stiffness matrix built by hand (the
focalisation condition of Harris' Shock and Vibration Handbook), the TRA
decoupling condition of Jeong & Singh (JSV 234(1), 2000) from a 4-point
layout solved in closed form, and the energies from a rotated copy of a model.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings

import vibiso
from tests.strategies import systems
from vibiso import AnalysisError, Isolator, RigidBody, System
from vibiso.analysis.decoupling import frame_axes
from vibiso.model.geometry import compose_rotations
from vibiso.model.labels import DOF_NAMES
from vibiso.model.system import DEFAULT_AXES

# ---------------------------------------------------------------- helpers

PROPERTY = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow],
                    phases=[Phase.explicit, Phase.reuse, Phase.generate])


def _point_mass_inertia(points, masses):
    """Tensor and model-file products ``[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` by definition."""
    points, masses = np.asarray(points, float), np.asarray(masses, float)
    tensor = sum(m * (p @ p * np.eye(3) - np.outer(p, p)) for p, m in zip(points, masses))
    x, y, z = points.T
    products = [np.sum(masses * x * y), np.sum(masses * y * z), np.sum(masses * x * z)]
    return tensor, [tensor[0, 0], tensor[1, 1], tensor[2, 2], *products]


def _box_layout(inertia, *, half=(0.6, 0.4, 0.3), k=(1e6, 4e5, 4e5), mass=500.0, name="body"):
    """A body on 8 identical vertical mounts at the corners of a box centred on its CoG."""
    body = RigidBody(name, mass, inertia, cog=[0.1, -0.2, 0.5])
    corners = [body.cog + np.array([sx * half[0], sy * half[1], sz * half[2]])
               for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    isolators = [Isolator(f"M{n}", name, c, [*k, 0, 0, 0]) for n, c in enumerate(corners)]
    return System(bodies=(body,), isolators=tuple(isolators))


def _rotated(system: System, rotation) -> System:
    """The same model turned rigidly by ``rotation`` about the origin."""
    q = np.asarray(rotation)
    bodies = tuple(RigidBody(b.name, b.mass, q @ b.inertia @ q.T, cog=q @ b.cog,
                             intermediate_of=b.intermediate_of) for b in system.bodies)
    isolators = tuple(replace(i, point_a=q @ i.point_a, point_b=q @ i.point_b, axes=q @ i.axes,
                              elastic_centre=None if i.elastic_centre is None
                              else q @ i.elastic_centre) for i in system.isolators)
    return System(bodies=bodies, isolators=isolators)


def _inclined_pair_system(a, b, phi_deg, p, q, *, depth=0.4):
    """Four mounts, a pair at x = +-a, b below the CoG, inclined by phi in the x-z plane.

    Each mount's axis p is tilted from the vertical towards the centre plane x = 0
    (a focalised layout); both lateral stiffnesses are q.  A second pair at
    y = +-depth mirrors the first, so the layout is symmetric about x = 0 and y = 0.
    """
    body = RigidBody("machine", 800.0, [120.0, 200.0, 160.0], cog=[0.0, 0.0, 1.0])
    isolators = []
    for sx in (-1, 1):
        for sy in (-1, 1):
            # rotation about y by +phi turns p (= z) towards +x: the mount at x = +a leans
            # its axis towards -x, so it turns by -phi.
            axes = compose_rotations([("y", -sx * phi_deg)]) @ DEFAULT_AXES
            isolators.append(Isolator(f"I{len(isolators)}", "machine",
                                      body.cog + [sx * a, sy * depth, -b],
                                      [p, q, q, 0.0, 0.0, 0.0], axes=axes))
    return System(bodies=(body,), isolators=tuple(isolators))


def _harris_height(a, phi_deg, p, q):
    """Height above the mounts of the x-force line of a symmetric inclined pair.

    Derived here from a planar (x, z, rotation about y) model: mount i at
    (x_i, -b) with axis n_i = (-sign(x_i) sin phi, cos phi) has stiffness
    p n n^T + q t t^T; a unit x-translation of the body gives each mount the
    force -K_i e_x, and the moment about a point at height z0 above the mounts
    vanishes for z0 = a (p - q) sin phi cos phi / (p sin^2 phi + q cos^2 phi).
    The focalised (decoupled) condition b = z0 is Harris' inclined-isolator
    condition, written as b / a = (p/q - 1) tan phi / (1 + (p/q) tan^2 phi).
    """
    s, c = np.sin(np.radians(phi_deg)), np.cos(np.radians(phi_deg))
    return a * (p - q) * s * c / (p * s * s + q * c * c)


def _planar_moment_height(a, phi_deg, p, q):
    """The same height found numerically from hand-built planar mount stiffnesses."""
    s, c = np.sin(np.radians(phi_deg)), np.cos(np.radians(phi_deg))
    total_fx, total_m = 0.0, 0.0  # force and moment about the mounts' midpoint, per unit ux
    for sign in (-1, 1):
        n, t = np.array([-sign * s, c]), np.array([c, sign * s])
        k = p * np.outer(n, n) + q * np.outer(t, t)
        fx, fz = -k @ [1.0, 0.0]
        total_fx += fx
        total_m += -(sign * a) * fz  # moment about y at the mounts' level: z fx - x fz
    # about a point z0 above the mounts the moment is total_m - z0 * total_fx
    return total_m / total_fx


# ------------------------------------------------------ kinetic energy in a frame


def test_global_frame_is_the_modes_kinetic_energy(single_stage):
    modes = vibiso.solve_modes(single_stage)
    energy = vibiso.frame_energy(single_stage, modes)
    assert energy.frame == "global" and energy.method == modes.method
    np.testing.assert_array_equal(energy.kinetic_energy, modes.kinetic_energy)


def test_principal_frame_of_a_turned_model_is_the_unturned_global_energy():
    """A model with diagonal inertia, turned 7 deg: its principal-frame energies are the
    unturned model's global ones (the principal axes turn with it)."""
    base = _box_layout([100.0, 180.0, 240.0])
    # make the mounts uneven so that the modes couple
    base = System(bodies=base.bodies, isolators=tuple(
        Isolator(i.name, i.body_a, i.point_a, i.stiffness * (1 + 0.3 * n), axes=i.axes)
        for n, i in enumerate(base.isolators)))
    turn = compose_rotations([("z", 7.0), ("x", -4.0), ("y", 3.0)])
    turned = _rotated(base, turn)
    assert np.abs(turned.bodies[0].inertia - np.diag(np.diag(turned.bodies[0].inertia))).max() > 1
    expected = vibiso.solve_modes(base).kinetic_energy
    energy = vibiso.frame_energy(turned, vibiso.solve_modes(turned), frame="principal")
    np.testing.assert_allclose(energy.kinetic_energy, expected, atol=1e-9)
    np.testing.assert_allclose(energy.axes[0], turn, atol=1e-12)
    # the same frame given by hand, as three vectors (rows)
    user = vibiso.frame_energy(turned, vibiso.solve_modes(turned), frame=turn.T)
    np.testing.assert_allclose(user.kinetic_energy, expected, atol=1e-9)
    assert user.frame == "user"
    # in the global frame the products of inertia share energy between rotations
    plain = vibiso.solve_modes(turned).kinetic_energy
    assert np.abs(plain - expected).max() > 1e-3


@PROPERTY
@given(systems(max_bodies=2, max_two_stage=1))
def test_energy_sums_to_one_in_every_frame(system):
    modes = vibiso.solve_modes(system)
    for frame in ("global", "principal", "tra", [[1, 1, 0], [0, 1, 1], [1, 0, 3]]):
        energy = vibiso.frame_energy(system, modes, frame=frame, torque_axis=[1, 0.2, 0.1])
        np.testing.assert_allclose(energy.kinetic_energy.sum(axis=0), 1.0, atol=1e-9)
        # a body's total is the same in every frame: only its split changes
        body_total = energy.kinetic_energy.reshape(len(system.bodies), 6, -1).sum(axis=1)
        np.testing.assert_allclose(body_total, modes.body_energy, atol=1e-9)
        # translations carry the same energy in any frame (the mass is m I)
        for n in range(len(system.bodies)):
            block = energy.kinetic_energy[6 * n:6 * n + 3].sum(axis=0)
            np.testing.assert_allclose(block, modes.kinetic_energy[6 * n:6 * n + 3].sum(axis=0),
                                       atol=1e-9)
        for n, body in enumerate(system.bodies):
            if body.intermediate_of:
                np.testing.assert_array_equal(energy.axes[n], np.eye(3))
        if frame == "principal":  # no cross terms in principal axes (intermediates stay global)
            for n, body in enumerate(system.bodies):
                if not body.intermediate_of:
                    assert energy.kinetic_energy[6 * n:6 * n + 6].min() > -1e-9


def test_a_decoupled_tra_mode_is_pure_roll_in_the_tra_frame():
    """A body with a product of inertia Ixy on a 6x6 spring at its CoG whose rotational
    part turns the TRA rotation into a torque along x: one mode is a pure rotation about the
    TRA, purity 1 in the TRA frame, and visibly not in the principal frame."""
    ixx, iyy, izz, pxy = 40.0, 60.0, 80.0, 12.0
    inertia = np.array([[ixx, -pxy, 0], [-pxy, iyy, 0], [0, 0, izz]])
    roll = np.array([iyy, pxy, 0.0]) / np.hypot(iyy, pxy)  # I^-1 e_x, by hand
    normal = np.array([-roll[1], roll[0], 0.0])  # perpendicular to the TRA
    k_rot = 3e4 * inertia + 5e5 * np.outer(normal, normal) + 2e5 * np.diag([0, 0, 1.0])
    stiffness = np.zeros((6, 6))
    stiffness[:3, :3] = np.diag([2e6, 3e6, 4e6])
    stiffness[3:, 3:] = k_rot
    body = RigidBody("engine", 150.0, [ixx, iyy, izz, pxy, 0.0, 0.0])
    system = System(bodies=(body,), isolators=(
        Isolator("mount", "engine", [0, 0, 0], stiffness, axes=np.eye(3)),))
    tra = vibiso.torque_roll_axis(system, "x", "engine")
    np.testing.assert_allclose(tra.direction, roll, atol=1e-14)
    modes = vibiso.solve_modes(system)
    pure = vibiso.purity(system, modes, ["engine.rx"], frame="tra", torque_axis="x")
    assert pure.values[0] == pytest.approx(1.0, abs=1e-12)
    assert modes.frequencies_hz[pure.modes[0]] == pytest.approx(np.sqrt(3e4) / (2 * np.pi))
    # in the global frame the TRA rotation's momentum I theta is along the torque (x), so
    # its energy velocity x momentum is all in rx too; in the principal frame it is not
    assert vibiso.purity(system, modes, "engine.rx").values[0] == pytest.approx(1.0, abs=1e-12)
    principal = vibiso.frame_energy(system, modes, frame="principal")
    assert principal.kinetic_energy[3:, pure.modes[0]].max() < 0.99
    check = vibiso.check_decoupling(system, "engine", frame="tra", torque_axis="x")
    assert "rx" in check.decoupled_dofs and not check.decoupled


# ------------------------------------------------------------------ purity


def test_purity_of_the_coupled_pair_against_a_two_dof_solution(single_stage):
    """The paper's machine: z is decoupled, y and rx form a pair; their purity from the
    2-DOF problem [[Kyy, Kyrx], [Kyrx, Krxrx]] / diag(m, Ixx) solved here."""
    modes = vibiso.solve_modes(single_stage)
    result = vibiso.purity(single_stage, modes, ["machine.y", "machine.rx", "machine.z"])
    k = vibiso.assemble(single_stage).stiffness[np.ix_([1, 3], [1, 3])]
    m = np.diag([single_stage.bodies[0].mass, single_stage.bodies[0].inertia[0, 0]])
    values, vectors = np.linalg.eig(np.linalg.solve(m, k))
    shares = (np.diag(m)[:, None] * vectors**2) / (np.diag(m) @ vectors**2)
    np.testing.assert_allclose(result.values[:2], shares.max(axis=1), rtol=1e-10)
    assert result.values[2] == pytest.approx(1.0, abs=1e-12)
    assert result.minimum == pytest.approx(shares.max(axis=1).min(), rel=1e-10)
    f_pair = np.sqrt(values) / (2 * np.pi)
    assert result.frequencies_hz[0] == pytest.approx(f_pair[np.argmax(shares[0])], rel=1e-10)
    assert result.dofs == ("machine.y", "machine.rx", "machine.z")


def test_purity_is_one_for_every_dof_of_a_decoupled_box_layout():
    system = _box_layout([100.0, 180.0, 240.0])
    result = vibiso.purity(system, vibiso.solve_modes(system), [f"body.{d}" for d in DOF_NAMES])
    np.testing.assert_allclose(result.values, 1.0, atol=1e-12)
    assert sorted(result.modes) == list(range(6))


def test_purity_and_energy_errors(single_stage):
    modes = vibiso.solve_modes(single_stage)
    with pytest.raises(AnalysisError, match=r"unknown DOF 'machine\.yy'.*machine\.y"):
        vibiso.purity(single_stage, modes, ["machine.yy"])
    with pytest.raises(AnalysisError, match="at least one DOF"):
        vibiso.purity(single_stage, modes, [])
    other = _box_layout([1.0, 1.0, 1.0])
    with pytest.raises(AnalysisError, match="not the modes of this system"):
        vibiso.frame_energy(other, modes)
    with pytest.raises(AnalysisError, match=r'unknown frame "principle".*"principal"'):
        vibiso.frame_energy(single_stage, modes, frame="principle")
    with pytest.raises(AnalysisError, match='frame "tra" needs the torque direction'):
        vibiso.frame_energy(single_stage, modes, frame="tra")
    with pytest.raises(AnalysisError, match="zero vector has no direction"):
        vibiso.purity(single_stage, modes, "machine.y", frame="tra", torque_axis=[0, 0, 0])
    with pytest.raises(AnalysisError, match="no modes to judge"):
        vibiso.purity(single_stage, vibiso.solve_modes(single_stage, fmax=1.0), "machine.y")


# ------------------------------------------------------------- user frames


def user_frame(axes):
    return frame_axes(_box_layout([1.0, 1.0, 1.0]), "body", axes)


def test_user_frame_is_orthonormalised_in_order():
    axes = user_frame([[2, 0, 0], [1, 3, 0], [5, 5, 0.5]])
    np.testing.assert_allclose(axes, np.eye(3), atol=1e-15)
    tilted = user_frame([[1, 1, 0], [0, 1, 0], [0, 0, 7]])
    np.testing.assert_allclose(tilted[:, 0], [2**-0.5, 2**-0.5, 0])
    np.testing.assert_allclose(tilted[:, 1], [-(2**-0.5), 2**-0.5, 0])
    np.testing.assert_allclose(tilted.T @ tilted, np.eye(3), atol=1e-15)


@pytest.mark.parametrize(("axes", "message"), [
    ([[1, 0, 0], [2, 0, 0], [0, 0, 1]], "degenerate: axis 2 lies in the span of axis 1"),
    ([[1, 0, 0], [0, 1, 0], [1, 1, 0]], "degenerate: axis 3 lies in the span of axis 1 and 2"),
    ([[1, 0, 0], [0, 0, 0], [0, 0, 1]], "axis 2 is the zero vector"),
    ([[1, 0, 0], [0, 1, 0], [0, 0, -1]], "left-handed"),
    ([[1, 0, 0], [0, 1, 0]], "three finite 3-vectors"),
    ([[1, 0, 0], [0, 1, 0], [0, 0, np.nan]], "three finite 3-vectors"),
])
def test_bad_user_frames(axes, message):
    with pytest.raises(AnalysisError, match=message):
        user_frame(axes)


def test_unknown_body_names_the_bodies(single_stage):
    with pytest.raises(AnalysisError, match=r"unknown body 'machin'.*\"machine\"\?.*machine"):
        frame_axes(single_stage, "machin", "global")
    with pytest.raises(AnalysisError, match="unknown body"):
        vibiso.elastic_centre(single_stage, "raft")
    with pytest.raises(AnalysisError, match="unknown body"):
        vibiso.torque_roll_axis(single_stage, "x", "nothing")


# -------------------------------------------------------------- principal axes


def test_principal_axes_of_a_turned_box():
    turn = compose_rotations([("z", 30.0), ("x", 10.0)])
    moments = np.array([100.0, 180.0, 240.0])
    body = RigidBody("b", 10.0, turn @ np.diag(moments) @ turn.T)
    system = System(bodies=(body,), isolators=(Isolator("i", "b", [0, 0, 0], np.ones(6)),))
    result = vibiso.principal_axes(system, "b")
    np.testing.assert_allclose(result.axes, turn, atol=1e-12)
    np.testing.assert_allclose(result.moments, moments, rtol=1e-12)
    assert np.linalg.det(result.axes) == pytest.approx(1.0)


def test_principal_axes_of_an_axisymmetric_body_keep_the_global_axes():
    system = _box_layout([100.0, 150.0, 150.0])
    result = vibiso.principal_axes(system, "body")
    np.testing.assert_allclose(result.axes, np.eye(3), atol=1e-15)


def test_whole_system_inertia_by_the_parallel_axis_rule(rafted):
    total = vibiso.principal_axes(rafted)
    cog = sum(b.mass * b.cog for b in rafted.bodies) / rafted.total_mass
    tensor = sum(b.inertia + b.mass * ((b.cog - cog) @ (b.cog - cog) * np.eye(3)
                                       - np.outer(b.cog - cog, b.cog - cog))
                 for b in rafted.bodies)
    np.testing.assert_allclose(total.point, cog, atol=1e-12)
    np.testing.assert_allclose(total.axes @ np.diag(total.moments) @ total.axes.T, tensor,
                               rtol=1e-12)
    assert total.body == "system"


# ------------------------------------------------------------- torque-roll axis


def test_tra_of_point_masses_tilts_towards_their_product_of_inertia():
    """Point masses with a positive product x*y: a torque about x rotates the body about
    an axis turned towards +y by atan(Ixy / Iyy) (I^-1 e_x = (Iyy, Ixy, 0) / det)."""
    points = [(1, 0.5, 0), (-1, -0.5, 0), (0, 0, 1), (0, 0, -1), (0, 1, 0), (0, -1, 0)]
    tensor, entries = _point_mass_inertia(points, np.ones(6))
    assert entries[3] == pytest.approx(1.0) and entries[4] == entries[5] == 0
    system = System(bodies=(RigidBody("b", 6.0, entries),),
                    isolators=(Isolator("i", "b", [0, 0, 0], np.ones(6)),))
    np.testing.assert_allclose(system.bodies[0].inertia, tensor, atol=1e-15)
    tra = vibiso.torque_roll_axis(system, [2.0, 0, 0], "b")
    iyy, ixy = entries[1], entries[3]
    assert np.degrees(np.arctan2(tra.direction[1], tra.direction[0])) == pytest.approx(
        np.degrees(np.arctan(ixy / iyy)), abs=1e-12)
    assert tra.direction[2] == 0.0
    assert tra.angle_deg == pytest.approx(np.degrees(np.arctan(0.25)), abs=1e-12)
    np.testing.assert_allclose(tra.frame.T @ tra.frame, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(tra.frame[:, 0], tra.direction)
    assert np.linalg.det(tra.frame) == pytest.approx(1.0)


@pytest.mark.parametrize("torque", [[1, 0, 0], [0.3, -0.2, 0.9], [0, 1, 1]])
def test_tra_of_an_axisymmetric_body(torque):
    """I = It 1 + (Ia - It) n n^T: I^-1 T = T_par / Ia + T_perp / It."""
    n = np.array([1.0, 2.0, 2.0]) / 3
    ia, it = 50.0, 200.0
    body = RigidBody("rotor", 40.0, it * np.eye(3) + (ia - it) * np.outer(n, n))
    system = System(bodies=(body,), isolators=(Isolator("i", "rotor", [0, 0, 0], np.ones(6)),))
    t = np.asarray(torque, float) / np.linalg.norm(torque)
    expected = (t @ n) * n / ia + (t - (t @ n) * n) / it
    tra = vibiso.torque_roll_axis(system, torque, "rotor")
    np.testing.assert_allclose(tra.direction, expected / np.linalg.norm(expected), atol=1e-14)
    along = vibiso.torque_roll_axis(system, 3 * n, "rotor")
    np.testing.assert_allclose(along.direction, n, atol=1e-14)
    assert along.angle_deg == pytest.approx(0.0, abs=1e-6)
    across = vibiso.torque_roll_axis(system, np.cross(n, [1, 0, 0]), "rotor")
    assert across.angle_deg == pytest.approx(0.0, abs=1e-6)


def test_tra_along_each_principal_axis_is_that_axis():
    turn = compose_rotations([("y", 25.0), ("z", -40.0)])
    body = RigidBody("b", 10.0, turn @ np.diag([30.0, 45.0, 60.0]) @ turn.T)
    system = System(bodies=(body,), isolators=(Isolator("i", "b", [0, 0, 0], np.ones(6)),))
    for axis in turn.T:
        tra = vibiso.torque_roll_axis(system, axis, "b")
        np.testing.assert_allclose(tra.direction, axis, atol=1e-13)


def test_tra_is_the_direction_of_the_mass_line_response(single_stage):
    """A second method: far above the modes a torque's rotation tends to -I^-1 T / w^2,
    so the receptance's direction is the TRA's.  The machine given a product of inertia."""
    machine = single_stage.bodies[0]
    tilted = RigidBody("machine", machine.mass, [2708.3, 5208.3, 4166.7, 600.0, -300.0, 450.0])
    system = System(bodies=(tilted,), isolators=single_stage.isolators)
    torque = np.array([0.8, 0.1, -0.6])
    response = vibiso.frf(system, [2e5], ["machine.Mx", "machine.My", "machine.Mz"],
                          ["machine.rx", "machine.ry", "machine.rz"])
    rotation = -(response.values[0].real @ torque)
    tra = vibiso.torque_roll_axis(system, torque, "machine")
    np.testing.assert_allclose(rotation / np.linalg.norm(rotation), tra.direction, atol=1e-6)


def test_tra_errors(single_stage):
    for bad, message in ((0, "expected a finite 3-vector"), ([1, 0], "expected a finite"),
                         ("w", 'unknown axis "w"'), ([0.0, 0.0, 0.0], "zero vector")):
        with pytest.raises(AnalysisError, match=message):
            vibiso.torque_roll_axis(single_stage, bad, "machine")


# ---------------------------------------------------------------- elastic centre


@pytest.mark.parametrize(("phi", "ratio"), [(20.0, 4.0), (35.0, 8.0), (50.0, 2.5)])
def test_inclined_pair_force_line_is_at_harris_height(phi, ratio):
    a, b, q = 0.45, 0.3, 2e5
    p = ratio * q
    system = _inclined_pair_system(a, b, phi, p, q)
    centre = vibiso.elastic_centre(system, "machine")
    height = _harris_height(a, phi, p, q)
    assert height == pytest.approx(_planar_moment_height(a, phi, p, q), rel=1e-12)
    mounts = system.bodies[0].cog[2] - b
    x_line = centre.force_lines[:, 0]
    np.testing.assert_allclose(centre.translation_axes[:, 0], [1, 0, 0], atol=1e-15)
    assert x_line[2] == pytest.approx(mounts + height, abs=1e-12)
    assert x_line[0] == pytest.approx(0.0, abs=1e-12) and abs(centre.force_pitch[0]) < 1e-12
    # the symmetry planes x = 0 and y = 0 hold the centre and the vertical force line
    assert centre.point[:2] == pytest.approx([0.0, 0.0], abs=1e-12)
    np.testing.assert_allclose(centre.force_lines[:2, 2], [0.0, 0.0], atol=1e-12)


def test_force_along_a_force_line_gives_pure_translation(single_stage):
    """The definition, checked by solving K u = load directly: a force along each
    translation axis through its force line rotates nothing, and one through the CoG does."""
    centre = vibiso.elastic_centre(single_stage, "machine")
    k = vibiso.assemble(single_stage).stiffness
    for i in range(3):
        d, point = centre.translation_axes[:, i], centre.force_lines[:, i]
        arm = point - centre.cog
        motion = np.linalg.solve(k, np.r_[d, np.cross(arm, d)])
        assert np.abs(motion[3:]).max() < 1e-12 * np.abs(motion[:3]).max()
    torque_motion = [np.linalg.solve(k, np.r_[0, 0, 0, e]) for e in centre.elastic_axes.T]
    for e, motion, line in zip(centre.elastic_axes.T, torque_motion, centre.torque_lines.T):
        rotation = motion[3:]
        assert np.linalg.norm(np.cross(rotation, e)) < 1e-9 * np.linalg.norm(rotation)
        at_line = motion[:3] + np.cross(rotation, line - centre.cog)
        assert np.linalg.norm(at_line) < 1e-9 * np.linalg.norm(rotation)


def test_paper_machine_has_two_force_lines_at_different_heights(single_stage):
    """The worked example of docs/decoupling.md: the +-30 deg mounts (in the y-z plane) put
    the y-force line at Harris' height above the mounts, the x-force line at the mounts."""
    centre = vibiso.elastic_centre(single_stage, "machine")
    iso = single_stage.isolators[0]
    p, lateral = iso.stiffness[0, 0], iso.stiffness[2, 2]  # axial, and r (in the y-z plane)
    height = _harris_height(0.5, 30.0, p, lateral)
    assert centre.force_lines[2, 1] == pytest.approx(-0.95 + height, abs=1e-12)
    assert centre.force_lines[2, 0] == pytest.approx(-0.95, abs=1e-12)
    assert not centre.exact
    assert centre.point[2] == pytest.approx((-0.95 + (-0.95 + height)) / 2, abs=1e-12)
    assert np.abs(centre.residual).max() == pytest.approx(height / 2, abs=1e-12)


@PROPERTY
@given(systems(max_bodies=1, max_two_stage=0))
def test_elastic_centre_moves_and_turns_with_the_model(system):
    turn = compose_rotations([("x", 20.0), ("z", 35.0)])
    before = vibiso.elastic_centre(system, system.bodies[0].name)
    after = vibiso.elastic_centre(_rotated(system, turn), system.bodies[0].name)
    scale = 1 + np.abs(before.point).max()
    np.testing.assert_allclose(after.point, turn @ before.point, atol=1e-7 * scale)
    np.testing.assert_allclose(after.residual, turn @ before.residual @ turn.T,
                               atol=1e-7 * scale)


def test_box_layout_has_an_exact_elastic_centre_at_the_cog():
    system = _box_layout([100.0, 180.0, 240.0])
    centre = vibiso.elastic_centre(system, "body")
    assert centre.exact
    np.testing.assert_allclose(centre.point, system.bodies[0].cog, atol=1e-12)
    np.testing.assert_allclose(centre.translation_stiffness, [8 * 4e5, 8 * 4e5, 8 * 1e6])


def test_elastic_centre_needs_stiffness_in_every_direction():
    body = RigidBody("b", 1.0, [1.0, 1.0, 1.0])
    isolators = tuple(Isolator(f"i{n}", "b", point, [1e5, 0, 0, 0, 0, 0])
                      for n, point in enumerate([[1, 0, 0], [-1, 1, 0], [-1, -1, 0]]))
    with pytest.raises(AnalysisError, match=r"no stiffness along \[.*rigid-body"):
        vibiso.elastic_centre(System(bodies=(body,), isolators=isolators), "b")


# --------------------------------------------------------------- decoupling check


@pytest.mark.parametrize("phi", [25.0, 40.0])
def test_harris_condition_decouples_x_and_pitch(phi):
    """Harris' focalisation: with b = a (p/q - 1) tan phi / (1 + (p/q) tan^2 phi) the
    x-ry coupling at the CoG vanishes, the elastic axis of the pair passes through the CoG;
    10 % off, it does not, and the check says which terms."""
    a, q, ratio = 0.5, 2e5, 6.0
    t = np.tan(np.radians(phi))
    b = a * (ratio - 1) * t / (1 + ratio * t * t)
    focal = vibiso.check_decoupling(_inclined_pair_system(a, b, phi, ratio * q, q), "machine")
    assert abs(focal.coupling[0, 4]) < 1e-12 and abs(focal.coupling[4, 0]) < 1e-12
    assert {"x", "ry", "z", "rz"} <= set(focal.decoupled_dofs)
    assert focal.elastic_centre.force_lines[2, 0] == pytest.approx(1.0, abs=1e-12)
    off = vibiso.check_decoupling(_inclined_pair_system(a, 1.1 * b, phi, ratio * q, q),
                                  "machine")
    assert "x" not in off.decoupled_dofs and "ry" not in off.decoupled_dofs
    assert ("stiffness", "x", "ry") in {t[:3] for t in off.terms}
    assert any("x-ry" in reason for reason in off.reasons)


def test_box_layout_is_decoupled_in_its_principal_frame():
    turn = compose_rotations([("z", 12.0)])
    system = _rotated(_box_layout([100.0, 180.0, 240.0]), turn)
    check = vibiso.check_decoupling(system, "body")
    assert check.decoupled and check.reasons == () and check.terms == ()
    assert np.abs(check.coupling).max() < 1e-12
    plain = vibiso.check_decoupling(system, "body", frame="global")
    assert not plain.decoupled
    assert any("products of inertia" in r for r in plain.reasons)
    assert any(t[0] == "mass" for t in plain.terms)


def test_tra_decoupling_of_a_four_point_layout():
    """Jeong & Singh's TRA decoupling, the simplest 4-point case: a body with a product of
    inertia Ixy has its TRA (torque along x) at gamma = atan(Ixy / Iyy) in the x-y plane;
    four vertical mounts in the CoG's plane at the corners of a rectangle (half-sides A, B)
    turned by psi about z give the rotational stiffness kz [[Sy2, -Sxy], [-Sxy, Sx2]],
    and the TRA rotation meets a torque along x only when Sxy / Sx2 = tan gamma:
    tan gamma B^2 t^2 - (A^2 - B^2) t + tan gamma A^2 = 0 with t = tan psi."""
    ixx, iyy, izz, pxy = 30.0, 70.0, 80.0, 10.0
    gamma = np.arctan(pxy / iyy)
    big, small, kz, kl = 0.6, 0.3, 2e5, 5e4
    tg = np.tan(gamma)
    t = ((big**2 - small**2) - np.sqrt((big**2 - small**2) ** 2 - 4 * tg**2 * big**2
                                       * small**2)) / (2 * tg * small**2)
    psi = np.degrees(np.arctan(t))

    def layout(angle):
        turn = compose_rotations([("z", angle)])
        body = RigidBody("engine", 120.0, [ixx, iyy, izz, pxy, 0.0, 0.0])
        corners = [turn @ [sx * big, sy * small, 0.0] for sx in (-1, 1) for sy in (-1, 1)]
        return System(bodies=(body,), isolators=tuple(
            Isolator(f"M{n}", "engine", c, [kz, kl, kl, 0, 0, 0]) for n, c in enumerate(corners)))

    system = layout(psi)
    check = vibiso.check_decoupling(system, "engine", frame="tra", torque_axis="x")
    assert "rx" in check.decoupled_dofs
    pure = vibiso.purity(system, vibiso.solve_modes(system), "engine.rx", frame="tra",
                         torque_axis="x")
    assert pure.values[0] == pytest.approx(1.0, abs=1e-10)
    off = vibiso.check_decoupling(layout(psi + 3.0), "engine", frame="tra", torque_axis="x")
    assert "rx" not in off.decoupled_dofs
    assert any(term[2] == "rx" for term in off.terms)


def test_check_decoupling_errors(single_stage):
    with pytest.raises(AnalysisError, match="tolerance must be a number between 0 and 1"):
        vibiso.check_decoupling(single_stage, "machine", tolerance=0)
    with pytest.raises(AnalysisError, match="unknown frame"):
        vibiso.check_decoupling(single_stage, "machine", frame="local")


# -------------------------------------------------------------- docs/decoupling.md


def test_docs_worked_example(monkeypatch):
    """Every number of the worked example in docs/decoupling.md, from the code and from
    the closed forms the page quotes."""
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[3]
    text = (root / "docs" / "decoupling.md").read_text()
    flat = " ".join(text.split())
    (block,) = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    monkeypatch.chdir(root)
    namespace: dict = {}
    exec(compile(block, "docs/decoupling.md", "exec"), namespace)
    centre, check, pure = namespace["centre"], namespace["check"], namespace["pure"]
    system = namespace["system"]
    height = _harris_height(0.5, 30.0, 1e7, 2.5e6)
    assert f"`h = {height:.4f}` m above the mounts" in flat
    assert f"x-force line at the mounts, `z = {centre.force_lines[2, 0]:.2f}` m" in flat
    assert f"y-force line at `z = {centre.force_lines[2, 1]:.4f}` m" in flat
    assert centre.force_lines[2, 1] == pytest.approx(-0.95 + height, abs=1e-12)
    assert not centre.exact
    assert f"nearest point is `z = {centre.point[2]:.4f}` m" in flat
    assert f"residual of {np.abs(centre.residual).max():.3f} m" in flat
    assert check.decoupled_dofs == ("z", "rz")
    assert f"`y-rx` {check.coupling[1, 3]:.3f} and `x-ry` {check.coupling[0, 4]:.3f}" in flat
    modes = vibiso.solve_modes(system)
    assert f"`pure.values` is {pure.values[0]:.3f} for both" in flat
    assert pure.values[1] == pytest.approx(pure.values[0], abs=1e-12)
    assert (f"mode {pure.modes[0] + 1} ({modes.frequencies_hz[pure.modes[0]]:.2f} Hz) is "
            f"{100 * pure.values[0]:.1f} % sway") in flat
    assert (f"mode {pure.modes[1] + 1} ({modes.frequencies_hz[pure.modes[1]]:.2f} Hz) "
            f"{100 * pure.values[1]:.1f} % roll") in flat
    # the largest reachable height, and the two focalising angles at y = +-1.3 m
    ratio, b, a = 4.0, 0.95, 1.3
    best = max(_harris_height(0.5, phi, 1e7, 2.5e6) for phi in np.linspace(1, 89, 8801))
    assert best == pytest.approx(0.5 * 3 / 4, rel=1e-6)
    assert "`0.5 * 3 / (2 * 2) = 0.375` m" in flat
    disc = np.sqrt((a * (ratio - 1)) ** 2 - 4 * ratio * b * b)
    angles = [np.degrees(np.arctan((a * (ratio - 1) + s * disc) / (2 * ratio * b)))
              for s in (-1, 1)]
    assert f"`φ = {angles[0]:.2f}°` and `φ = {angles[1]:.2f}°`" in flat
    for phi in angles:
        assert _harris_height(a, phi, 1e7, 2.5e6) == pytest.approx(b, rel=1e-12)
        moved = System(bodies=system.bodies, isolators=tuple(
            replace(iso, point_a=[iso.point_a[0], np.sign(iso.point_a[1]) * a, iso.point_a[2]],
                    point_b=None,
                    axes=compose_rotations([("x", np.sign(iso.point_a[1]) * phi)])
                    @ DEFAULT_AXES) for iso in system.isolators))
        focal = vibiso.check_decoupling(moved, "machine")
        assert abs(focal.coupling[1, 3]) < 1e-12 and {"y", "rx"} <= set(focal.decoupled_dofs)
        values = vibiso.purity(moved, vibiso.solve_modes(moved), ["machine.y", "machine.rx"]).values
        np.testing.assert_allclose(values, 1.0, atol=1e-12)
    # the genset
    genset = vibiso.load(root / "examples" / "genset_on_raft.toml")
    g_centre = vibiso.elastic_centre(genset, "genset")
    assert g_centre.exact
    np.testing.assert_allclose(g_centre.point, [0, 0, 0.25], atol=1e-12)
    tra = vibiso.torque_roll_axis(genset, [1, 0, 1], "genset")
    expected = np.array([1 / 672.5, 0, 1 / 1690.0])
    np.testing.assert_allclose(tra.direction, expected / np.linalg.norm(expected), atol=1e-14)
    shown = ", ".join(f"{v + 0.0:.4g}" for v in tra.direction)
    assert f"TRA is `[{shown}]`" in flat
    assert f"{tra.angle_deg:.1f}° from the torque" in flat


# --------------------------------------------------------------------- the command


def _run(capsys, *argv):
    from vibiso.cli import main

    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_cli_text_and_json(capsys):
    import json
    from pathlib import Path

    model = str(Path(__file__).resolve().parents[3] / "examples" / "paper_single_stage.toml")
    status, out, _ = _run(capsys, "decoupling", model, "--torque-axis", "x")
    assert status == 0
    assert "elastic centre [0, 0, -0.7644] m (nearest point, none exact" in out
    assert "force along [0, 1, 0] translates purely through [0, 0, -0.5788] m" in out
    assert "principal frame: decoupled DOFs z, rz" in out
    assert "machine.y 95.4%" in out
    status, out, _ = _run(capsys, "decoupling", model, "--json", "--frame", "global",
                          "--torque-axis", "0,0,1")
    data = json.loads(out)
    system = vibiso.load(model)
    (body,) = data["bodies"]
    assert data["frame"] == "global" and body["name"] == "machine"
    assert body["decoupled_dofs"] == ["z", "rz"]
    assert body["elastic_centre"]["point"][2] == pytest.approx(-0.7644, abs=1e-4)
    assert body["torque_roll_axis"]["direction"] == pytest.approx([0, 0, 1])
    np.testing.assert_allclose(data["kinetic_energy"], vibiso.solve_modes(system).kinetic_energy)
    status, out, _ = _run(capsys, "decoupling", model, "--frame", "0,1,0,-1,0,0,0,0,1",
                          "--json")
    data = json.loads(out)
    assert data["frame"] == "user" and data["bodies"][0]["frame_axes"][0] == [0, 1, 0]


@pytest.mark.parametrize(("argv", "message"), [
    (["--frame", "tra"], "needs the torque direction"),
    (["--frame", "principle"], 'unknown frame "principle"'),
    (["--frame", "1,0,0"], "--frame: expected 9 comma-separated numbers"),
    (["--torque-axis", "1,0"], "--torque-axis: expected 3 comma-separated numbers"),
    (["--torque-axis", "0,0,0"], "zero vector"),
    (["--body", "machin"], "unknown body 'machin'"),
])
def test_cli_errors(capsys, argv, message):
    from pathlib import Path

    model = str(Path(__file__).resolve().parents[3] / "examples" / "paper_single_stage.toml")
    status, _, err = _run(capsys, "decoupling", model, *argv)
    assert status == 1 and message in err


def test_a_rotation_without_stiffness_still_shows_its_inertial_coupling():
    """Mounts on one line (the x axis through the CoG) give rx no stiffness; with a product
    of inertia Ixy a unit ry motion is then not a mode, and its coupling into rx is
    -M_ij / sqrt(M_ii M_jj) (the stiffness-less row is scaled by lam_j M_ii)."""
    body = RigidBody("b", 50.0, [10.0, 20.0, 25.0, 3.0, 0.0, 0.0])
    isolators = tuple(Isolator(f"i{n}", "b", [x, 0, 0], [4e5, 1e5, 2e5, 0, 0, 0])
                      for n, x in enumerate((-0.5, 0.0, 0.5)))
    system = System(bodies=(body,), isolators=isolators)
    check = vibiso.check_decoupling(system, "b", frame="global")
    assert check.dof_labels == ("x", "y", "z", "rx", "ry", "rz")
    assert check.stiffness[3, 3] == 0.0
    m = body.inertia
    assert check.coupling[3, 4] == pytest.approx(-m[0, 1] / np.sqrt(m[0, 0] * m[1, 1]),
                                                 rel=1e-12)
    assert "ry" not in check.decoupled_dofs and "rx" in check.decoupled_dofs


def test_whole_system_of_one_body_is_that_body(single_stage):
    whole, one = vibiso.elastic_centre(single_stage), vibiso.elastic_centre(single_stage,
                                                                            "machine")
    assert whole.body == "system" and whole.method == "system as one rigid body"
    assert one.method == "body, others fixed"
    np.testing.assert_allclose(whole.stiffness, one.stiffness, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(whole.point, one.point, atol=1e-12)


def test_rafted_system_on_its_lower_mounts(rafted):
    """The whole rafted system moving as one body meets only its lower mounts when the
    upper ones are bushings (the paper's element, with point_a and point_b apart, is
    strained by a rigid motion of both bodies): its stiffness is theirs, carried to the
    system's CoG by hand."""
    from vibiso.model.geometry import block_rotation, point_transfer

    paper = vibiso.elastic_centre(rafted).stiffness
    rafted = replace(rafted, isolators=tuple(
        iso if iso.grounded else replace(iso, formulation="bushing")
        for iso in rafted.isolators))
    cog = sum(b.mass * b.cog for b in rafted.bodies) / rafted.total_mass
    expected = np.zeros((6, 6))
    for iso in rafted.isolators:
        if iso.grounded:
            g = block_rotation(iso.axes).T @ point_transfer(iso.point_a - cog)
            expected += g.T @ iso.stiffness @ g
    centre = vibiso.elastic_centre(rafted)
    np.testing.assert_allclose(centre.stiffness, expected, rtol=1e-9,
                               atol=1e-9 * np.abs(expected).max())
    assert np.abs(paper - expected).max() > 1e-3 * np.abs(expected).max()


# ---------------------------------------------------------------------- the report


def test_report_section_for_each_main_body():
    from pathlib import Path

    pytest.importorskip("jinja2")
    from vibiso.report.decoupling import section

    genset = vibiso.load(Path(__file__).resolve().parents[3] / "examples"
                         / "genset_on_raft.toml")
    result = section(genset, vibiso.Plan(genset))
    assert result.id == "decoupling" and result.figures == {}
    assert "<td class=\"text\">genset</td>" in result.html
    assert "<td>[0, 0, 0.25]</td><td>0.65</td><td class=\"text\">yes</td>" in result.html
    assert "genset: translation and rotation are coupled (x-ry, y-rx)" in result.html
    # a body whose mounts give no lateral stiffness: its row says why
    body = RigidBody("b", 1.0, [1.0, 1.0, 1.0])
    bare = System(bodies=(body,), isolators=tuple(
        Isolator(f"i{n}", "b", point, [1e5, 0, 0, 0, 0, 0])
        for n, point in enumerate([[1, 0, 0], [-1, 1, 0], [-1, -1, 0]])))
    assert "no stiffness along" in section(bare, vibiso.Plan(bare)).html


def test_report_page_has_the_section():
    pytest.importorskip("jinja2")
    from vibiso.report import render_report
    from vibiso.report.data import collect

    page = render_report(collect(_box_layout([100.0, 180.0, 240.0])))
    assert '<section id="decoupling">' in page and '<a href="#decoupling">Decoupling</a>' in page
    assert "x, y, z, rx, ry, rz" in page


def test_pitch_is_the_screw_of_an_asymmetric_mounting():
    """Where no line gives pure motion, the pitch says what is left: a force f d through
    the force line rotates the body by -pitch Crr d, and a torque about an elastic axis
    moves the points of its torque line along it by -pitch times the rotation
    (Crr the rotational block of K^-1, found here by numpy)."""
    rng = np.random.default_rng(7)
    body = RigidBody("b", 200.0, [30.0, 45.0, 50.0, 4.0, -2.0, 3.0], cog=[0.1, 0.2, 0.6])
    isolators = []
    for n in range(4):
        axes = compose_rotations([("x", rng.uniform(-40, 40)), ("y", rng.uniform(-40, 40)),
                                  ("z", rng.uniform(0, 90))]) @ DEFAULT_AXES
        isolators.append(Isolator(f"i{n}", "b", rng.uniform(-0.8, 0.8, 3) * [1, 1, 0.3],
                                  [*rng.uniform(1e5, 1e6, 3), *rng.uniform(0, 1e3, 3)],
                                  axes=axes))
    system = System(bodies=(body,), isolators=tuple(isolators))
    centre = vibiso.elastic_centre(system, "b")
    assert not centre.exact and np.abs(centre.force_pitch).min() > 1e-4
    k = vibiso.assemble(system).stiffness
    crr = np.linalg.inv(k)[3:, 3:]
    for d, line, pitch in zip(centre.translation_axes.T, centre.force_lines.T,
                              centre.force_pitch):
        motion = np.linalg.solve(k, np.r_[d, np.cross(line - body.cog, d)])
        np.testing.assert_allclose(motion[3:], -pitch * crr @ d, atol=1e-12 * np.abs(crr).max())
    for e, line, pitch in zip(centre.elastic_axes.T, centre.torque_lines.T,
                              centre.torque_pitch):
        motion = np.linalg.solve(k, np.r_[0, 0, 0, e])
        at_line = motion[:3] + np.cross(motion[3:], line - body.cog)
        np.testing.assert_allclose(at_line, -pitch * motion[3:], atol=1e-9 * np.abs(motion).max())


def test_whole_system_check_of_one_body_is_that_bodys(single_stage):
    whole = vibiso.check_decoupling(single_stage)
    one = vibiso.check_decoupling(single_stage, "machine")
    assert whole.body == "system" and whole.decoupled_dofs == one.decoupled_dofs
    np.testing.assert_allclose(whole.coupling, one.coupling, atol=1e-12)
