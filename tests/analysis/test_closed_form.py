"""Closed-form cases: a mass on one spring, a body on a symmetric set of mounts,
and the uniaxial two-stage system of the paper's Figure 4b, with damping."""

import numpy as np
import pytest

import vibiso

K_LOCAL = [4e6, 1e6, 2e6, 3e4, 5e4, 7e4]  # along p, q, r; about p, q, r
MASS, INERTIA = 200.0, [10.0, 14.0, 18.0]


def _on_one_spring(loss_factor=0.0, damping=(0.0,) * 6, axes=None):
    body = vibiso.RigidBody("m", MASS, INERTIA)
    iso = vibiso.Isolator("k", "m", [0, 0, 0], K_LOCAL, loss_factor=loss_factor,
                          damping=damping,
                          **({} if axes is None else {"axes": axes}))
    return vibiso.System((body,), (iso,))


def test_mass_on_one_spring_frequencies():
    """At the CoG every direction is its own oscillator: p = z, q = x, r = y."""
    stiffness = dict(zip(["z", "x", "y", "rz", "rx", "ry"], K_LOCAL))
    inertia = dict(zip(["rx", "ry", "rz"], INERTIA))
    expected = sorted(np.sqrt(stiffness[d] / (inertia[d] if d.startswith("r") else MASS))
                      / (2 * np.pi) for d in stiffness)
    np.testing.assert_allclose(vibiso.solve_modes(_on_one_spring()).frequencies_hz, expected,
                               rtol=1e-12)


def test_mass_on_one_spring_axial_along_x():
    """With p turned to global x, the axial stiffness acts along x."""
    axes = vibiso.isolator_axes(axes={"p": [1, 0, 0], "q": [0, 1, 0]})
    f = vibiso.frf(_on_one_spring(axes=axes), [0.0], ["m.Fx"], ["m.x"]).values[0, 0, 0]
    assert f == pytest.approx(1 / K_LOCAL[0], rel=1e-12)


@pytest.mark.parametrize("kind", ["receptance", "mobility", "accelerance"])
def test_mass_on_one_spring_frf_with_both_dampings(kind):
    eta, c = 0.08, 900.0
    system = _on_one_spring(loss_factor=eta, damping=[c, 0, 0, 0, 0, 0])
    f = np.array([0.0, 3.0, 22.5, 80.0])
    w = 2 * np.pi * f
    # hysteretic damping is eta sign(w): none at 0 Hz
    receptance = 1 / (K_LOCAL[0] * (1 + 1j * eta * np.sign(w)) + 1j * w * c - w**2 * MASS)
    factor = {"receptance": 1, "mobility": 1j * w, "accelerance": -w**2}[kind]
    got = vibiso.frf(system, f, ["m.Fz"], ["m.z"], kind=kind).values[:, 0, 0]
    np.testing.assert_allclose(got, factor * receptance, rtol=1e-12, atol=1e-300)


def test_mass_on_one_spring_force_transmissibility():
    eta, c = 0.05, 1200.0
    system = _on_one_spring(loss_factor=eta, damping=[c, 0, 0, 0, 0, 0])
    f = np.geomspace(1, 500, 50)
    w = 2 * np.pi * f
    k = K_LOCAL[0] * (1 + 1j * eta) + 1j * w * c
    expected = k / (k - w**2 * MASS)
    got = vibiso.transmitted_forces(system, f, "m.Fz").component("Fz")[:, 0]
    np.testing.assert_allclose(got, expected, rtol=1e-12)


def test_body_on_four_mounts_at_cog_height():
    """Mounts at (+-a, +-b, 0): bounce 4k/m, roll (4 k b^2 + 4 k_rx)/Ixx, pitch likewise."""
    a, b = 0.8, 0.3
    m, ixx, iyy, izz = 500.0, 40.0, 90.0, 110.0
    kp, kq, kr, krp, krq, krr = 1e6, 2e5, 3e5, 1e3, 2e3, 3e3
    body = vibiso.RigidBody("m", m, [ixx, iyy, izz])
    system = vibiso.single_stage(body, [[a, b, 0], [a, -b, 0], [-a, b, 0], [-a, -b, 0]],
                                 [kp, kq, kr, krp, krq, krr])
    # q = x, r = y: lateral x uses kq, y uses kr; yaw about z: rotation about p plus
    # the lateral springs at radius: kq b^2 + kr a^2.
    omega2 = {
        "z": 4 * kp / m, "x": 4 * kq / m, "y": 4 * kr / m,
        "rx": 4 * (kp * b**2 + krq) / ixx,
        "ry": 4 * (kp * a**2 + krr) / iyy,
        "rz": 4 * (kq * b**2 + kr * a**2 + krp) / izz,
    }
    expected = sorted(np.sqrt(list(omega2.values())) / (2 * np.pi))
    np.testing.assert_allclose(vibiso.solve_modes(system).frequencies_hz, expected, rtol=1e-12)


def _uniaxial_two_stage(m0, m1, k1, k2, eta1=0.0, eta2=0.0):
    """Figure 4b built from a two-stage isolator under the body's CoG."""
    body = vibiso.RigidBody("m0", m0, [5.0, 5.0, 5.0])
    # Only the axial (p = z) direction matters: z decouples when the isolator
    # sits at the CoG.  The other directions get stiffness so nothing is rigid.
    upper = [k1, 1e5, 1e5, 1e3, 1e3, 1e3]
    lower = [k2, 1e5, 1e5, 1e3, 1e3, 1e3]
    mass, up, low = vibiso.two_stage_isolator(
        "I", "m0", [0, 0, 0], upper, mass=m1, inertia=[0.1, 0.1, 0.1], loss_factor=eta1,
        lower_stiffness=lower, lower_loss_factor=eta2)
    return vibiso.System((body, mass), (up, low))


def test_uniaxial_two_stage_natural_frequencies():
    m0, m1, k1, k2 = 1000.0, 80.0, 2e6, 5e6
    # det([[k1 - w2 m0, -k1], [-k1, k1 + k2 - w2 m1]]) = 0
    a, b, c = m0 * m1, -(k1 * m1 + (k1 + k2) * m0), k1 * k2
    w2 = np.array([(-b - s * np.sqrt(b * b - 4 * a * c)) / (2 * a) for s in (1, -1)])
    freq = vibiso.solve_modes(_uniaxial_two_stage(m0, m1, k1, k2))
    z_modes = [k for k in range(len(freq)) if
               freq.kinetic_energy[[2, 8], k].sum() > 0.999]  # m0.z and I.mass.z
    np.testing.assert_allclose(freq.frequencies_hz[z_modes], np.sqrt(w2) / (2 * np.pi),
                               rtol=1e-12)


def test_uniaxial_two_stage_transmissibility_with_loss_factors():
    m0, m1, k1, k2, eta1, eta2 = 1000.0, 80.0, 2e6, 5e6, 0.1, 0.2
    system = _uniaxial_two_stage(m0, m1, k1, k2, eta1, eta2)
    f = np.geomspace(0.5, 2000, 80)
    w = 2 * np.pi * f
    c1, c2 = k1 * (1 + 1j * eta1), k2 * (1 + 1j * eta2)
    expected = c1 * c2 / ((c1 - w**2 * m0) * (c1 + c2 - w**2 * m1) - c1**2)
    got = vibiso.transmitted_forces(system, f, "m0.Fz").component("Fz")[:, 0]
    np.testing.assert_allclose(got, expected, rtol=1e-10)
    # and the asymptote: -80 dB/decade, i.e. |T| ~ |c1 c2| / (w^4 m0 m1)
    assert abs(got[-1]) == pytest.approx(abs(c1 * c2) / (w[-1] ** 4 * m0 * m1), rel=2e-3)
