"""Property-based tests on random valid models (strategies in ``strategies.py``).

Each test checks a claim that must hold for every model, against an
independent reference: a second way of computing the same thing (virtual
work, ``numpy.linalg.inv``), a symmetry (reciprocity, invariance under
moving or turning the model, the isotropy of an axisymmetric element) or a
conservation law (Newton's second law for the whole model).

Tolerances are relative to the scale of the quantity compared.  FRFs are
compared after scaling by ``sqrt(diag(M))`` on both sides, which makes the
mixed units (m/N, rad/(N m), ...) comparable; frequencies are drawn away
from resonance (``off_resonance_frequencies``) so that solving the dynamic
stiffness twice must agree closely.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

import vibiso
from tests.strategies import box_inertia, off_resonance_frequencies, rotations, systems
from vibiso.model.system import DEFAULT_AXES, DOF_NAMES, GROUND, LOAD_NAMES

PROPERTY = settings(max_examples=30, deadline=None)


# --- helpers -------------------------------------------------------------------------------

def _loads(system: vibiso.System) -> list[str]:
    """Every unit load label, in the same order as ``system.dof_labels``."""
    return [f"{body.name}.{load}" for body in system.bodies for load in LOAD_NAMES]


def _mass_scale(system: vibiso.System) -> NDArray[np.float64]:
    """``sqrt(diag(M))``: scales an FRF matrix to comparable, unit-free-ish entries."""
    return np.sqrt(np.diag(vibiso.assemble(system).mass))


def _assert_close_scaled(actual: NDArray[np.complex128], desired: NDArray[np.complex128],
                         scale: NDArray[np.float64], rtol: float) -> None:
    """``D actual D == D desired D`` to ``rtol`` of the largest entry, per frequency."""
    a = scale[:, None] * actual * scale[None, :]
    d = scale[:, None] * desired * scale[None, :]
    for k in range(len(a)):
        assert_allclose(a[k], d[k], rtol=0, atol=rtol * np.abs(d[k]).max())


def _local_deflections(system: vibiso.System, isolator: vibiso.Isolator) -> NDArray[np.float64]:
    """``(6, ndof)``: the isolator's deflection in its local axes per unit of each DOF.

    Written from first principles, without vibiso.model.geometry: a point at lever
    arm ``r`` from the CoG of a body moving by ``x`` and turning by ``alpha``
    moves by ``x + alpha x r`` and turns by ``alpha``; the deflection is
    body_a's motion at point_a minus body_b's at point_b, turned into p, q, r.
    """
    out = np.zeros((6, system.ndof))
    a = isolator.axes
    for name, point, sign in ((isolator.body_a, isolator.point_a, 1.0),
                              (isolator.body_b, isolator.point_b, -1.0)):
        if name == GROUND:
            continue
        n = system.body_index[name]
        arm = point - system.bodies[n].cog
        for k, unit in enumerate(np.eye(3)):
            out[:3, 6 * n + k] += sign * a.T @ unit
            out[:3, 6 * n + 3 + k] += sign * a.T @ np.cross(unit, arm)
            out[3:, 6 * n + 3 + k] += sign * a.T @ unit
    return out


def _turned(system: vibiso.System, rot: NDArray[np.float64]) -> vibiso.System:
    """The whole model turned about the origin by ``rot``."""
    bodies = [replace(b, cog=rot @ b.cog, inertia=rot @ b.inertia @ rot.T)
              for b in system.bodies]
    isolators = [replace(i, point_a=rot @ i.point_a, point_b=rot @ i.point_b, axes=rot @ i.axes)
                 for i in system.isolators]
    return replace(system, bodies=tuple(bodies), isolators=tuple(isolators))


def _moved(system: vibiso.System, shift: NDArray[np.float64]) -> vibiso.System:
    """The whole model moved by ``shift``."""
    bodies = [replace(b, cog=b.cog + shift) for b in system.bodies]
    isolators = [replace(i, point_a=i.point_a + shift, point_b=i.point_b + shift)
                 for i in system.isolators]
    return replace(system, bodies=tuple(bodies), isolators=tuple(isolators))


def _energy_by_cluster(modes: vibiso.Modes,
                       like: vibiso.Modes | None = None) -> NDArray[np.float64]:
    """Body energy summed over each cluster of (nearly) repeated frequencies.

    Within a repeated frequency the mode shapes are any M-orthonormal basis of
    its eigenspace, so only the sum over the cluster is defined: it is a
    trace of the spectral projector, the same for every basis.  The clusters
    are those of ``like`` (default ``modes``), so two results line up.
    """
    lam = (like or modes).frequencies_hz ** 2
    breaks = np.flatnonzero(np.diff(lam) > 1e-6 * lam[-1]) + 1
    return np.array([modes.body_energy[:, group].sum(axis=1)
                     for group in np.split(np.arange(len(lam)), breaks)])


_VECTORS = st.tuples(*[st.floats(-10.0, 10.0)] * 3).map(np.array)


# --- 1. the matrices -----------------------------------------------------------------------

@PROPERTY
@given(systems())
def test_matrices_are_symmetric_and_definite(system: vibiso.System) -> None:
    """M and K are symmetric, M is positive definite, K, the structural and the viscous
    damping matrices are positive semi-definite: each is a sum of ``L^T k L`` with a
    symmetric positive semi-definite element matrix ``k`` (and ``eta >= 0``)."""
    mats = vibiso.assemble(system)
    for matrix in (mats.mass, mats.stiffness, mats.structural, mats.damping):
        assert_allclose(matrix, matrix.T, rtol=0, atol=1e-12 * np.abs(matrix).max())
    assert np.linalg.eigvalsh(mats.mass).min() > 0
    for matrix in (mats.stiffness, mats.structural, mats.damping):
        eigenvalues = np.linalg.eigvalsh(matrix)
        assert eigenvalues.min() >= -1e-12 * max(eigenvalues.max(), 0.0)


@PROPERTY
@given(systems())
def test_matrices_equal_virtual_work(system: vibiso.System) -> None:
    """K, the structural and the damping matrix are the Hessians of the isolators'
    strain (and dissipation) energy ``1/2 d^T k d`` with the deflection ``d`` built from
    cross products in local axes (a second method); M is ``blockdiag(m I, inertia)``."""
    mats = vibiso.assemble(system)
    stiffness, structural, damping = (np.zeros((system.ndof, system.ndof)) for _ in range(3))
    for iso in system.isolators:
        g = _local_deflections(system, iso)
        stiffness += g.T @ iso.stiffness @ g
        structural += iso.loss_factor * g.T @ iso.stiffness @ g
        damping += g.T @ iso.damping @ g
    for actual, desired in ((mats.stiffness, stiffness), (mats.structural, structural),
                            (mats.damping, damping)):
        assert_allclose(actual, desired, rtol=0,
                        atol=1e-12 * max(np.abs(desired).max(), 1e-300))
    mass = np.zeros((system.ndof, system.ndof))
    for n, body in enumerate(system.bodies):
        mass[6 * n:6 * n + 3, 6 * n:6 * n + 3] = body.mass * np.eye(3)
        mass[6 * n + 3:6 * n + 6, 6 * n + 3:6 * n + 6] = body.inertia
    assert_allclose(mats.mass, mass, rtol=1e-15, atol=0)


# --- 2. the modes --------------------------------------------------------------------------

@PROPERTY
@given(systems())
def test_modes_are_orthonormal(system: vibiso.System) -> None:
    """The modes solve ``K phi = w^2 M phi``: ascending non-negative frequencies,
    ``Phi^T M Phi = I``, ``Phi^T K Phi = diag(w^2)``, and energy fractions that are
    shares of 1 (per body never negative: ``phi_b^T M_b phi_b`` with ``M_b`` definite)."""
    mats = vibiso.assemble(system)
    modes = vibiso.solve_modes(system)
    freq, phi = modes.frequencies_hz, modes.shapes
    assert len(modes) == system.ndof == phi.shape[1]
    assert np.all(freq >= 0) and np.all(np.diff(freq) >= 0)
    omega2 = (2 * np.pi * freq) ** 2
    assert_allclose(phi.T @ mats.mass @ phi, np.eye(system.ndof), rtol=0, atol=1e-10)
    assert_allclose(phi.T @ mats.stiffness @ phi, np.diag(omega2), rtol=0,
                    atol=1e-10 * omega2.max())
    assert_allclose(modes.kinetic_energy.sum(axis=0), 1.0, rtol=0, atol=1e-10)
    assert np.all(modes.body_energy >= -1e-12)
    assert_allclose(modes.body_energy.sum(axis=0), 1.0, rtol=0, atol=1e-10)
    per_body = modes.kinetic_energy.reshape(len(system.bodies), len(DOF_NAMES), -1).sum(axis=1)
    assert_allclose(modes.body_energy, per_body, rtol=0, atol=1e-12)
    assert len(modes.descriptions) == len(modes) and all(modes.descriptions)


# --- 3. reciprocity ------------------------------------------------------------------------

@PROPERTY
@given(systems(damped=True), st.data())
def test_frf_is_reciprocal(system: vibiso.System, data: st.DataObject) -> None:
    """Maxwell-Betti: the response of DOF i to unit load j equals that of DOF j to load i
    (``x`` <-> ``Fx``, ..., ``rz`` <-> ``Mz``), damping included, because the dynamic
    stiffness ``K (1 + i eta) + i w C - w^2 M`` is complex symmetric (no conjugate)."""
    freq = np.concatenate([[0.0], data.draw(off_resonance_frequencies(system))])
    h = vibiso.frf(system, freq, _loads(system), system.dof_labels).values
    _assert_close_scaled(h, np.swapaxes(h, 1, 2), _mass_scale(system), rtol=1e-10)


# --- 4. the static limit and the dynamic stiffness -----------------------------------------

def _without_loss_factors(system: vibiso.System) -> vibiso.System:
    return replace(system, isolators=tuple(replace(i, loss_factor=0.0)
                                           for i in system.isolators))


@PROPERTY
@given(systems(), st.data())
def test_static_frf_is_inverse_stiffness(system: vibiso.System, data: st.DataObject) -> None:
    """At 0 Hz the receptance is the static flexibility ``inv(K)`` (``numpy.linalg.inv``,
    a second solver), viscous damping or not; any subset of inputs and outputs picks
    those entries.  (Structural damping is taken out: see the xfail test below.)"""
    system = _without_loss_factors(system)
    n = system.ndof
    rows = data.draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=n, unique=True))
    cols = data.draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=n, unique=True))
    inputs = [_loads(system)[j] for j in cols]
    outputs = [system.dof_labels[i] for i in rows]
    flexibility = np.linalg.inv(vibiso.assemble(system).stiffness)
    full = vibiso.frf(system, 0.0, _loads(system), system.dof_labels).values
    _assert_close_scaled(full, flexibility[None], _mass_scale(system), rtol=1e-10)
    picked = vibiso.frf(system, 0.0, inputs, outputs).values[0]
    # the same numbers, to rounding (solver paths may sum in a different order)
    assert_allclose(picked, full[0][np.ix_(rows, cols)], rtol=1e-9,
                    atol=1e-12 * np.abs(full).max())


def test_static_frf_ignores_structural_damping() -> None:
    """Hysteretic damping ``i eta K`` stands for a loss per cycle: there is no cycle at
    0 Hz (the model is ``i eta sign(w) K``), and a rubber mount under a static load
    deflects by ``F / k``.  One body on one spring, k = 1e5 N/m, eta = 0.3."""
    body = vibiso.RigidBody(name="m", mass=10.0, inertia=[1.0, 1.0, 1.0])
    spring = vibiso.Isolator(name="I1", body_a="m", point_a=[0.0, 0.0, 0.0],
                             stiffness=[1e5] * 3 + [1e3] * 3, loss_factor=0.3)
    system = vibiso.System(bodies=(body,), isolators=(spring,))
    assert_allclose(vibiso.frf(system, 0.0, ["m.Fz"], ["m.z"]).values[0, 0, 0], 1e-5, rtol=1e-12)


@PROPERTY
@given(systems(), st.data())
def test_frf_equals_inverse_dynamic_stiffness(system: vibiso.System,
                                              data: st.DataObject) -> None:
    """At f > 0 the receptance is the inverse of the dynamic stiffness assembled here from
    the matrices, ``K + i S + i w C - w^2 M`` (``numpy.linalg.inv``, a second solver)."""
    mats = vibiso.assemble(system)
    freq = data.draw(off_resonance_frequencies(system))
    h = vibiso.frf(system, freq, _loads(system), system.dof_labels).values
    omega = 2 * np.pi * freq
    reference = np.array([
        np.linalg.inv(mats.stiffness + 1j * mats.structural + 1j * w * mats.damping
                      - w**2 * mats.mass) for w in omega])
    _assert_close_scaled(h, reference, _mass_scale(system), rtol=1e-10)


# --- 5. invariance under moving and turning the whole model --------------------------------

@PROPERTY
@given(systems(), _VECTORS)
def test_moving_the_model_changes_nothing(system: vibiso.System,
                                          shift: NDArray[np.float64]) -> None:
    """Only relative positions enter the physics: moving every body and point by the
    same vector keeps the frequencies and each body's share of every mode's energy."""
    before, after = vibiso.solve_modes(system), vibiso.solve_modes(_moved(system, shift))
    fmax = before.frequencies_hz.max()
    assert_allclose(after.frequencies_hz, before.frequencies_hz, rtol=1e-9, atol=1e-12 * fmax)
    assert_allclose(_energy_by_cluster(after, before), _energy_by_cluster(before), rtol=0,
                    atol=1e-8)


@PROPERTY
@given(systems(), rotations())
def test_turning_the_model_changes_nothing(system: vibiso.System,
                                           rot: NDArray[np.float64]) -> None:
    """Space is isotropic: turning every position, inertia (``R I R^T``) and isolator frame
    (``R A``) about the origin keeps the frequencies and each body's energy shares, and
    the matrices turn as ``Q K Q^T`` with ``Q = blockdiag(R, R, ...)`` (one R per 3 DOFs)."""
    turned = _turned(system, rot)
    q = np.kron(np.eye(2 * len(system.bodies)), rot)
    for name in ("mass", "stiffness", "structural", "damping"):
        original, new = getattr(vibiso.assemble(system), name), getattr(vibiso.assemble(turned),
                                                                        name)
        assert_allclose(new, q @ original @ q.T, rtol=0,
                        atol=1e-12 * max(np.abs(original).max(), 1e-300))
    before, after = vibiso.solve_modes(system), vibiso.solve_modes(turned)
    fmax = before.frequencies_hz.max()
    assert_allclose(after.frequencies_hz, before.frequencies_hz, rtol=1e-9, atol=1e-12 * fmax)
    assert_allclose(_energy_by_cluster(after, before), _energy_by_cluster(before), rtol=0,
                    atol=1e-8)


@PROPERTY
@given(rotations(), rotations(), rotations(), st.floats(1.0, 100.0))
def test_two_stage_mass_turns_with_its_isolator(principal: NDArray[np.float64],
                                                frame: NDArray[np.float64],
                                                turn: NDArray[np.float64], mass: float) -> None:
    """A two-stage isolator's intermediate inertia is given in its unturned frame and turns
    with it: with the default axes it is the inertia given, and turning the axes by R
    turns it to ``R J R^T``, as turning the whole model does to every body."""
    given_inertia = box_inertia(mass, np.array([0.2, 0.3, 0.5]), principal)

    def intermediate(axes: NDArray[np.float64]) -> NDArray[np.float64]:
        body, _, _ = vibiso.two_stage_isolator("T", "machine", [0.0, 0.0, 0.0], [1e5] * 6,
                                               mass=mass, inertia=given_inertia, axes=axes)
        return body.inertia

    scale = np.abs(given_inertia).max()
    assert_allclose(intermediate(DEFAULT_AXES), given_inertia, rtol=0, atol=1e-14 * scale)
    axes = frame @ DEFAULT_AXES
    assert_allclose(intermediate(turn @ axes), turn @ intermediate(axes) @ turn.T, rtol=0,
                    atol=1e-12 * scale)


# --- 6. the local frame of an isolator ------------------------------------------------------

@PROPERTY
@given(systems(), st.data())
def test_axisymmetric_isolator_ignores_turn_about_its_axis(system: vibiso.System,
                                                          data: st.DataObject) -> None:
    """An element with equal q and r stiffness, translational and rotational
    (``[kp, kq, kq, kl, kx, kx]``, damping alike), looks the same from any angle about
    its p axis: turning q and r in their plane leaves every matrix unchanged."""
    n = data.draw(st.integers(0, len(system.isolators) - 1))
    iso = system.isolators[n]
    kp, kq, kl, kx = (data.draw(st.floats(1e3, 1e7)) for _ in range(4))
    cp, cq, cl, cx = (data.draw(st.floats(0.0, 1e4)) for _ in range(4))
    angle = data.draw(st.floats(-np.pi, np.pi))
    symmetric = replace(iso, stiffness=[kp, kq, kq, kl, kx, kx], damping=[cp, cq, cq, cl, cx, cx])
    spun = replace(symmetric,
                   axes=Rotation.from_rotvec(angle * iso.axes[:, 0]).as_matrix() @ iso.axes)
    assert_allclose(spun.axes[:, 0], iso.axes[:, 0], atol=1e-14)

    def with_element(element: vibiso.Isolator) -> vibiso.System:
        elements = list(system.isolators)
        elements[n] = element
        return replace(system, isolators=tuple(elements))

    a, b = vibiso.assemble(with_element(symmetric)), vibiso.assemble(with_element(spun))
    for name in ("stiffness", "structural", "damping"):
        desired = getattr(a, name)
        assert_allclose(getattr(b, name), desired, rtol=0,
                        atol=1e-12 * max(np.abs(desired).max(), 1e-300))


@PROPERTY
@given(systems(), rotations(), st.data())
def test_isolator_frame_is_a_change_of_basis(system: vibiso.System, g: NDArray[np.float64],
                                             data: st.DataObject) -> None:
    """Local axes are only a basis: axes ``A G`` with the local matrices given in the
    new basis, ``G6^T k G6`` (``G6 = blockdiag(G, G)``), describe the same element."""
    n = data.draw(st.integers(0, len(system.isolators) - 1))
    iso = system.isolators[n]
    g6 = np.kron(np.eye(2), g)
    rebased = replace(iso, axes=iso.axes @ g, stiffness=g6.T @ iso.stiffness @ g6,
                      damping=g6.T @ iso.damping @ g6)
    elements = list(system.isolators)
    elements[n] = rebased
    other = vibiso.assemble(replace(system, isolators=tuple(elements)))
    for name in ("stiffness", "structural", "damping"):
        desired = getattr(vibiso.assemble(system), name)
        assert_allclose(getattr(other, name), desired, rtol=0,
                        atol=1e-12 * max(np.abs(desired).max(), 1e-300))


# --- 7. Newton: the forces on the ground ---------------------------------------------------

def _body_motions(system: vibiso.System, freq: NDArray[np.float64],
                  load: str) -> NDArray[np.complex128]:
    """``(nfreq, nbodies, 6)`` receptance of every body's CoG motion to ``load``."""
    h = vibiso.frf(system, freq, [load], system.dof_labels).values[:, :, 0]
    return h.reshape(len(freq), len(system.bodies), len(DOF_NAMES))


@PROPERTY
@given(systems(), st.data())
def test_ground_force_balances_inertia(system: vibiso.System, data: st.DataObject) -> None:
    """Newton's second law for all bodies together: the isolators between bodies cancel,
    so the force on the ground is the applied force minus the bodies' mass times
    acceleration, ``F_ground = F + w^2 sum(m_b x_b)``; at 0 Hz it is the applied force."""
    body = data.draw(st.sampled_from(system.bodies))
    component = data.draw(st.integers(0, 2))
    load = f"{body.name}.{LOAD_NAMES[component]}"
    freq = np.concatenate([[0.0], data.draw(off_resonance_frequencies(system))])
    omega2 = (2 * np.pi * freq) ** 2
    x = _body_motions(system, freq, load)[:, :, :3]
    masses = np.array([b.mass for b in system.bodies])
    inertial = omega2[:, None] * np.einsum("b,fbi->fi", masses, x)
    applied = np.eye(3)[component]
    transmitted = vibiso.transmitted_forces(system, freq, load)
    scale = 1.0 + np.abs(transmitted.values[..., :3]).sum(axis=1).max(axis=1)
    error = transmitted.resultant()[:, :3] - (applied + inertial)
    assert np.all(np.abs(error) <= 1e-11 * scale[:, None])
    assert_allclose(transmitted.resultant()[0, :3], applied, rtol=0, atol=1e-11)


@PROPERTY
@given(systems(coincident_points=True), st.data())
def test_ground_moment_balances_angular_inertia(system: vibiso.System,
                                                data: st.DataObject) -> None:
    """Angular momentum about the origin, when every element's two points coincide (each
    then passes on a moment and a force along one line of action, so joints between
    bodies cancel): ``M_ground = M + w^2 sum(I_b alpha_b + m_b c_b x x_b)``, where ``M``
    is the applied load's moment about the origin."""
    body = data.draw(st.sampled_from(system.bodies))
    component = data.draw(st.integers(0, 5))
    load = f"{body.name}.{LOAD_NAMES[component]}"
    freq = np.concatenate([[0.0], data.draw(off_resonance_frequencies(system))])
    omega2 = (2 * np.pi * freq) ** 2
    q = _body_motions(system, freq, load)
    x, alpha = q[..., :3], q[..., 3:]
    masses = np.array([b.mass for b in system.bodies])
    cogs = np.array([b.cog for b in system.bodies])
    inertias = np.array([b.inertia for b in system.bodies])
    angular = (np.einsum("bij,fbj->fi", inertias, alpha)
               + np.einsum("b,fbi->fi", masses, np.cross(cogs[None], x)))
    unit = np.eye(6)[component]
    applied = unit[3:] + np.cross(body.cog, unit[:3])
    transmitted = vibiso.transmitted_forces(system, freq, load)
    moments = transmitted.values[..., 3:] + np.cross(transmitted.points[None],
                                                     transmitted.values[..., :3])
    scale = 1.0 + np.abs(moments).sum(axis=1).max(axis=1)
    error = transmitted.resultant()[:, 3:] - (applied + omega2[:, None] * angular)
    assert np.all(np.abs(error) <= 1e-11 * scale[:, None])


# --- 8. ways of giving an isolator's orientation -------------------------------------------

_STEPS = st.lists(st.tuples(st.sampled_from("xyz"), st.floats(-360.0, 360.0)), max_size=5)


@PROPERTY
@given(_STEPS, st.floats(0.1, 10.0), st.floats(0.1, 10.0))
def test_orientation_forms_agree(steps: list[tuple[str, float]], p_length: float,
                                 q_length: float) -> None:
    """``rotations_deg`` (successive turns about fixed global axes, composed here with
    scipy), ``axes`` (p and q of any length) and ``matrix`` give the same frame."""
    turn = Rotation.identity()
    for axis, angle in steps:
        turn = Rotation.from_euler(axis, angle, degrees=True) * turn  # later turns act last
    expected = turn.as_matrix() @ DEFAULT_AXES
    from_steps = vibiso.isolator_axes(rotations_deg=steps)
    assert_allclose(from_steps, expected, rtol=0, atol=1e-12)
    from_axes = vibiso.isolator_axes(axes={"p": p_length * expected[:, 0],
                                           "q": q_length * expected[:, 1]})
    assert_allclose(from_axes, expected, rtol=0, atol=1e-12)
    assert_allclose(vibiso.isolator_axes(matrix=expected), expected, rtol=0, atol=0)
    assert_allclose(np.cross(from_steps[:, 0], from_steps[:, 1]), from_steps[:, 2], atol=1e-12)


def test_default_orientation_is_p_up() -> None:
    """The unrotated frame is p = z, q = x, r = y (a fixed reference for the above)."""
    assert_allclose(vibiso.isolator_axes(), [[0, 1, 0], [0, 0, 1], [1, 0, 0]], atol=0)
    assert_allclose(vibiso.isolator_axes(rotations_deg=[("x", 90.0)])[:, 0], [0, -1, 0],
                    atol=1e-15)

