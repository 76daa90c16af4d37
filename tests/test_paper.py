"""The paper's examples: Table 6, the rafted modes named in the text, the
high-frequency roll-off rule and the shapes of Figures 9 and 10, and the
assembled matrices against the paper's own equations written out again here.

Every reference number is from the paper; see tests/reference/README.md.
"""

import numpy as np
import pytest
from scipy.signal import argrelmax

import vibiso
from vibiso.model.geometry import skew

TABLE6_LOWEST = [3.46, 4.93, 7.55, 9.96, 10.90, 10.97]
TABLE6_GROUP_MEANS = [14.53, 17.17, 32.37, 120.83, 174.38, 193.47]


def test_table6_lowest_six_frequencies(two_stage):
    freq = vibiso.solve_modes(two_stage).frequencies_hz
    assert len(freq) == 42
    assert np.round(freq[:6], 2).tolist() == TABLE6_LOWEST


def test_table6_intermediate_group_means(two_stage):
    groups = vibiso.solve_modes(two_stage).frequencies_hz[6:].reshape(6, 6)
    assert np.round(groups.mean(axis=1), 2).tolist() == TABLE6_GROUP_MEANS


def test_table6_descriptions_of_machine_modes(two_stage):
    text = vibiso.solve_modes(two_stage).descriptions
    assert text[0] == "x translation of machine"
    assert text[1] == "y translation of machine"
    assert text[2] == "z translation of machine"
    # "gamma rotation of m0 coupled to y displacement of intermediate masses 1, 2, 5, 6"
    assert text[3].startswith("rz rotation of machine coupled to")
    assert "y translation of intermediate masses I1, I2, I5, I6" in text[3]
    # "beta rotation of m0 coupled to x displacement of all intermediate masses"
    assert text[4] == "ry rotation of machine coupled to x translation of all intermediate masses"
    # "alpha rotation of m0 coupled to y displacement of all intermediate masses"
    assert text[5].startswith("rx rotation of machine coupled to y")
    assert text[5].endswith("translation of all intermediate masses")


@pytest.mark.parametrize(("group", "phrase"), [
    (0, "x translation of intermediate mass"),
    (1, "coupled y and z translation of intermediate mass"),
    (2, "coupled y and z translation of intermediate mass"),
    (3, "coupled ry and rz rotation of intermediate mass"),
    (4, "coupled ry and rz rotation of intermediate mass"),
    (5, "rx rotation of intermediate mass"),
])
def test_table6_descriptions_of_intermediate_mass_groups(two_stage, group, phrase):
    text = vibiso.solve_modes(two_stage).descriptions[6 + 6 * group:12 + 6 * group]
    # Table 6 describes each group of six as a whole; most of its modes must say it.
    assert sum(t.startswith(phrase) for t in text) >= 4, text


def test_rafted_vertical_modes(rafted):
    """Text under Figure 8: z modes at 6.68 and 16.87 Hz with little motion elsewhere."""
    modes = vibiso.solve_modes(rafted)
    z_rows = [modes.dof_labels.index("machine.z"), modes.dof_labels.index("raft.z")]
    for target in (6.68, 16.87):
        k = int(np.argmin(abs(modes.frequencies_hz - target)))
        assert round(modes.frequencies_hz[k], 2) == target
        assert modes.kinetic_energy[z_rows, k].sum() > 0.99
        assert "z translation of machine" in modes.descriptions[k]
        assert "z translation of raft" in modes.descriptions[k]


@pytest.mark.parametrize(("name", "slope"), [("single_stage", -40), ("two_stage", -80),
                                             ("rafted", -80)])
@pytest.mark.parametrize("load", ["machine.Fz", "machine.Mx"])
def test_high_frequency_roll_off(request, name, slope, load):
    """Summed vertical force falls 40 dB/decade (single) or 80 (two-stage) above 1.5 f_max.

    The rule is asymptotic: from 1.5 f_max on the curve falls at least that fast,
    and from 3 f_max on it is within 1.5 dB/decade of it.
    """
    system = request.getfixturevalue(name)
    f_max = vibiso.solve_modes(system).frequencies_hz.max()
    f = np.array([1.5, 15.0, 3.0, 30.0]) * f_max
    db = 20 * np.log10(vibiso.transmitted_forces(system, f, load).summed_magnitude("Fz"))
    assert db[1] - db[0] <= slope + 0.5
    assert db[3] - db[2] == pytest.approx(slope, abs=1.5)


def test_figure9_static_limit_is_the_applied_force(paper_system):
    """At low frequency the foundation carries the whole 1 N (every mount pushes down)."""
    force = vibiso.transmitted_forces(paper_system, [0.0, 0.01],
                                      "machine.Fz").summed_magnitude("Fz")
    assert force == pytest.approx([1.0, 1.0], rel=1e-4)


@pytest.mark.slow
@pytest.mark.parametrize(("name", "peaks"), [
    ("single_stage", [11.11]),           # the z mode only: Fz excites nothing else
    ("two_stage", [7.55, 16.09, 32.77]),
    ("rafted", [6.68, 16.87]),           # the two z modes named in the text
])
def test_figure9_resonances(request, name, peaks):
    system = request.getfixturevalue(name)
    f = np.geomspace(1, 1000, 20000)
    force = vibiso.transmitted_forces(system, f, "machine.Fz").summed_magnitude("Fz")
    maxima = argrelmax(force)[0]
    # Resonances amplify the 1 N; the sum of magnitudes also has small cusps
    # where one mount's force passes through zero, which are not resonances.
    found = f[maxima[force[maxima] > 1.0]]
    assert found == pytest.approx(peaks, rel=2e-3)


@pytest.mark.slow
def test_figure10_shows_the_17_32_and_193_hz_groups(two_stage):
    """'The effects of the modes at 17 Hz, 32 Hz, and 193 Hz can be seen in Figure 10.'"""
    groups = vibiso.solve_modes(two_stage).frequencies_hz[6:].reshape(6, 6)
    f = np.geomspace(1, 1000, 40000)
    force = vibiso.transmitted_forces(two_stage, f, "machine.Mx").summed_magnitude("Fz")
    peaks = f[argrelmax(force)[0]]
    for g in (1, 2, 5):
        low, high = groups[g].min() * 0.999, groups[g].max() * 1.001
        assert np.any((peaks >= low) & (peaks <= high)), (g, peaks)
    for g in (0, 3, 4):  # x-translation and ry/rz groups are not excited by rx
        low, high = groups[g].min() * 0.999, groups[g].max() * 1.001
        assert not np.any((peaks >= low) & (peaks <= high)), (g, peaks)


def test_figure10_static_limit_balances_the_moment(single_stage, two_stage):
    """A 1 N m moment about x is carried by a couple of vertical forces at y = +-0.5 m
    (and the mounts' own rotational and inclined stiffness): their net is zero."""
    for system in (single_stage, two_stage):
        result = vibiso.transmitted_forces(system, [0.0], "machine.Mx")
        assert result.component("Fz").sum() == pytest.approx(0.0, abs=1e-12)
        assert result.resultant()[0, 3] == pytest.approx(1.0, rel=1e-10)


# --- The assembled matrices against the paper's equations, written out again ---

TABLE2 = np.diag([1e7, 2e6, 2.5e6, 3e6, 4e6, 5e6])


def _paper_axes(n):
    """Isolator n (1-based): inclined +30 deg about x when odd, -30 when even."""
    return vibiso.isolator_axes(rotations_deg=[("x", 30.0 if n % 2 else -30.0)])


def _k_parts(n):
    a = _paper_axes(n)
    return a @ TABLE2[:3, :3] @ a.T, a @ TABLE2[3:, 3:] @ a.T  # eqs. 7-8 (10-13, 35-38)


TABLE3 = [(1, .5, -.95), (1, -.5, -.95), (0, .5, -.95), (0, -.5, -.95), (-1, .5, -.95),
          (-1, -.5, -.95)]


def test_single_stage_matrix_is_equations_3_to_9(single_stage):
    kxx, kxa, kaa = np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3))
    for n, r0 in enumerate(TABLE3, start=1):
        kx, ka = _k_parts(n)
        r = skew(r0)                        # eq. 9
        kxx += kx                           # eq. 4
        kxa += kx @ r.T                     # eq. 5
        kaa += r @ kx @ r.T + ka            # eq. 6
    expected = np.block([[kxx, kxa], [kxa.T, kaa]])
    np.testing.assert_allclose(vibiso.assemble(single_stage).stiffness, expected, rtol=1e-12,
                               atol=1e-3)
    mass = np.diag([10000.0] * 3 + [10000 * (1 + 2.25) / 12, 10000 * (4 + 2.25) / 12,
                                    10000 * (4 + 1) / 12])
    np.testing.assert_allclose(vibiso.assemble(single_stage).mass, mass, rtol=1e-12)


def test_two_stage_matrix_is_equations_16_to_34(two_stage):
    """Rows of eqs. 16, 23, 27, 29 for each isolator; DOFs [machine, I1.mass, ... I6.mass]."""
    k = np.zeros((42, 42))
    x0, a0 = slice(0, 3), slice(3, 6)
    for n, r0 in enumerate(TABLE3, start=1):
        kx, ka = _k_parts(n)                 # upper and lower springs are the same
        r = skew(r0)
        xi, ai = slice(6 * n, 6 * n + 3), slice(6 * n + 3, 6 * n + 6)
        # eq. 16: machine force row
        k[x0, x0] += kx
        k[x0, a0] += kx @ r.T
        k[x0, xi] -= kx
        # eq. 23: machine moment row
        k[a0, a0] += ka + r @ kx @ r.T
        k[a0, ai] -= ka
        k[a0, x0] += r @ kx
        k[a0, xi] -= r @ kx
        # eq. 27: intermediate mass force row (upper + lower spring)
        k[xi, xi] += kx + kx
        k[xi, x0] -= kx
        k[xi, a0] -= kx @ r.T
        # eq. 29: intermediate mass moment row
        k[ai, a0] -= ka
        k[ai, ai] += ka + ka
    np.testing.assert_allclose(vibiso.assemble(two_stage).stiffness, k, rtol=1e-12, atol=1e-3)


TABLE4_R1 = [(1, .85, .2), (1, -.85, .2), (0, .85, .2), (0, -.85, .2), (-1, .85, .2),
             (-1, -.85, .2)]
TABLE5 = [(1, .85, -.2), (1, -.85, -.2), (0, .85, -.2), (0, -.85, -.2), (-1, .85, -.2),
          (-1, -.85, -.2)]


def test_rafted_matrix_is_equations_42_to_64(rafted):
    """Rows of eqs. 42, 47, 49 and 54, with the upper isolator's two different points."""
    x0, a0, x1, a1 = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)
    k = np.zeros((12, 12))
    for n, (r0, r1) in enumerate(zip(TABLE3, TABLE4_R1), start=1):
        kx, ka = _k_parts(n)
        r0, r1 = skew(r0), skew(r1)
        k[x0, x0] += kx                             # eq. 42
        k[x0, a0] += kx @ r0.T
        k[x0, x1] -= kx
        k[x0, a1] -= kx @ r1.T
        k[a0, a0] += ka + r0 @ kx @ r0.T            # eq. 47
        k[a0, a1] -= ka + r0 @ kx @ r1.T
        k[a0, x0] += r0 @ kx
        k[a0, x1] -= r0 @ kx
        k[x1, x0] -= kx                             # eq. 49, upper part
        k[x1, a0] -= kx @ r0.T
        k[x1, x1] += kx
        k[x1, a1] += kx @ r1.T
        k[a1, x0] -= r1 @ kx                        # eq. 54, upper part
        k[a1, a0] -= r1 @ kx @ r0.T + ka
        k[a1, x1] += r1 @ kx
        k[a1, a1] += ka + r1 @ kx @ r1.T
    for n, r1j in enumerate(TABLE5, start=1):
        kx, ka = _k_parts(n)
        r1j = skew(r1j)
        k[x1, x1] += kx                             # eq. 49, lower part
        k[x1, a1] += kx @ r1j.T
        k[a1, x1] += r1j @ kx                       # eq. 54, lower part
        k[a1, a1] += ka + r1j @ kx @ r1j.T
    np.testing.assert_allclose(vibiso.assemble(rafted).stiffness, k, rtol=1e-12, atol=1e-3)


def test_builders_make_the_same_systems_as_the_example_files(single_stage, two_stage, rafted):
    def block(m, a, b, c):
        return [m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12]

    machine = vibiso.RigidBody("machine", 10000.0, block(10000.0, 2, 1, 1.5))
    raft = vibiso.RigidBody("raft", 12000.0, block(12000.0, 3, 2, 0.4), cog=[0, 0, -1.15])
    axes = [_paper_axes(n) for n in range(1, 7)]
    stiffness = np.diag(TABLE2)
    built = [
        vibiso.single_stage(machine, TABLE3, stiffness, axes=axes),
        vibiso.two_stage(machine, TABLE3, stiffness, axes=axes, intermediate_mass=500.0,
                         intermediate_inertia=block(500.0, 0.4, 0.3, 0.2)),
        vibiso.rafted(machine, raft, TABLE3, TABLE4_R1, TABLE5, stiffness, upper_axes=axes,
                      lower_axes=axes),
    ]
    for made, loaded in zip(built, (single_stage, two_stage, rafted)):
        assert made.dof_labels == loaded.dof_labels
        np.testing.assert_allclose(vibiso.assemble(made).stiffness,
                                   vibiso.assemble(loaded).stiffness,
                                   rtol=1e-12, atol=1e-6)
        np.testing.assert_allclose(vibiso.assemble(made).mass, vibiso.assemble(loaded).mass,
                                   rtol=1e-12)
