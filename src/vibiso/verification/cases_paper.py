"""The paper's examples (Tables 1-6, its text and rules), the project's closed
forms, and conservation laws: the independent references the tests use."""

from __future__ import annotations

import numpy as np

import vibiso

from ..model.units import angular, hertz
from .case import Case, Check
from .models import example

G = 9.81
TABLE6_LOWEST = [3.46, 4.93, 7.55, 9.96, 10.90, 10.97]
TABLE6_GROUP_MEANS = [14.53, 17.17, 32.37, 120.83, 174.38, 193.47]
PAPER = ("*Analytical Modelling of Single and Two-Stage Vibration Isolation Systems* "
         "(`shared/seed/`)")
SYSTEMS = ("paper_single_stage", "paper_two_stage", "paper_rafted")


def _printed(quantity, printed, value, unit="Hz"):
    """A value printed with two decimals: within half a unit of the last digit."""
    return Check(quantity, printed, float(value), 0.005 / abs(printed), unit)


def table6_lowest():
    freq = vibiso.solve_modes(example("paper_two_stage")).frequencies_hz
    return [_printed(f"mode {n}", ref, freq[n - 1]) for n, ref in enumerate(TABLE6_LOWEST, 1)]


def table6_groups():
    groups = vibiso.solve_modes(example("paper_two_stage")).frequencies_hz[6:].reshape(6, 6)
    return [_printed(f"mean of modes {7 + 6 * n}-{12 + 6 * n}", ref, groups[n].mean())
            for n, ref in enumerate(TABLE6_GROUP_MEANS)]


def rafted_z_modes():
    modes = vibiso.solve_modes(example("paper_rafted"))
    rows = [modes.dof_labels.index("machine.z"), modes.dof_labels.index("raft.z")]
    checks = []
    for target in (6.68, 16.87):
        k = int(np.argmin(abs(modes.frequencies_hz - target)))
        checks.append(_printed(f"z mode near {target} Hz", target, modes.frequencies_hz[k]))
        checks.append(Check("its kinetic energy in machine.z + raft.z ('little or no motion "
                            "of other DOFs')", 1.0, float(modes.kinetic_energy[rows, k].sum()),
                            0.01))
    return checks


def roll_off():
    checks = []
    for name, slope in zip(SYSTEMS, (-40.0, -80.0, -80.0)):
        system = example(name)
        f_max = vibiso.solve_modes(system).frequencies_hz.max()
        f = np.array([3.0, 30.0]) * f_max
        for load in ("machine.Fz", "machine.Mx"):
            db = 20 * np.log10(vibiso.transmitted_forces(system, f, load).summed_magnitude("Fz"))
            checks.append(Check(f"{name}, {load}: slope from 3 to 30 f_max", slope,
                                float(db[1] - db[0]), 1.5 / abs(slope), "dB/decade"))
    return checks


def static_limits():
    checks = []
    for name in SYSTEMS:
        system = example(name)
        force = vibiso.transmitted_forces(system, [0.0], "machine.Fz").summed_magnitude("Fz")[0]
        checks.append(Check(f"{name}: Figure 9 at 0 Hz, sum |F_z| for 1 N", 1.0, float(force),
                            1e-9, "N"))
    for name in SYSTEMS[:2]:
        result = vibiso.transmitted_forces(example(name), [0.0], "machine.Mx")
        resultant = result.resultant()[0]
        checks.append(Check(f"{name}: Figure 10 at 0 Hz, foundation moment M_x for 1 N m", 1.0,
                            float(resultant[3].real), 1e-9, "N m"))
        checks.append(Check(f"{name}: net F_z on the foundation for 1 N m", 0.0,
                            float(resultant[2].real), 1e-9, "N", scale=1.0))
    return checks


def _skew(r):
    """The paper's eq. 9, R = [[0, -rz, ry], [rz, 0, -rx], [-ry, rx, 0]]."""
    x, y, z = r
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _paper_parts(n):
    """Isolator n (1-based): Table 2 inclined +30 deg about x when odd, -30 when even;
    eqs. 7-8 (10-13): K_x = A K_p A^T, K_alpha = A K_lambda A^T."""
    t = np.radians(30.0 if n % 2 else -30.0)
    c, s_ = np.cos(t), np.sin(t)
    # columns of the unrotated frame: p = z, q = x, r = y
    a = np.array([[1, 0, 0], [0, c, -s_], [0, s_, c]]) @ np.array([[0.0, 1, 0], [0, 0, 1],
                                                                     [1, 0, 0]])
    kp, kl = np.diag([1e7, 2e6, 2.5e6]), np.diag([3e6, 4e6, 5e6])
    return a @ kp @ a.T, a @ kl @ a.T


TABLE3 = [(1, .5, -.95), (1, -.5, -.95), (0, .5, -.95), (0, -.5, -.95), (-1, .5, -.95),
          (-1, -.5, -.95)]
TABLE4_R1 = [(1, .85, .2), (1, -.85, .2), (0, .85, .2), (0, -.85, .2), (-1, .85, .2),
             (-1, -.85, .2)]
TABLE5 = [(1, .85, -.2), (1, -.85, -.2), (0, .85, -.2), (0, -.85, -.2), (-1, .85, -.2),
          (-1, -.85, -.2)]


def _single_stage_k():
    kxx, kxa, kaa = np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3))
    for n, r0 in enumerate(TABLE3, start=1):
        kx, ka = _paper_parts(n)
        r = _skew(r0)
        kxx += kx                                  # eq. 4
        kxa += kx @ r.T                            # eq. 5
        kaa += r @ kx @ r.T + ka                   # eq. 6
    return np.block([[kxx, kxa], [kxa.T, kaa]])


def _two_stage_k():
    k = np.zeros((42, 42))
    x0, a0 = slice(0, 3), slice(3, 6)
    for n, r0 in enumerate(TABLE3, start=1):
        kx, ka = _paper_parts(n)
        r = _skew(r0)
        xi, ai = slice(6 * n, 6 * n + 3), slice(6 * n + 3, 6 * n + 6)
        k[x0, x0] += kx                            # eq. 16
        k[x0, a0] += kx @ r.T
        k[x0, xi] -= kx
        k[a0, a0] += ka + r @ kx @ r.T             # eq. 23
        k[a0, ai] -= ka
        k[a0, x0] += r @ kx
        k[a0, xi] -= r @ kx
        k[xi, xi] += kx + kx                       # eq. 27
        k[xi, x0] -= kx
        k[xi, a0] -= kx @ r.T
        k[ai, a0] -= ka                            # eq. 29
        k[ai, ai] += ka + ka
    return k


def _rafted_k():
    x0, a0, x1, a1 = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)
    k = np.zeros((12, 12))
    for n, (p0, p1) in enumerate(zip(TABLE3, TABLE4_R1), start=1):
        kx, ka = _paper_parts(n)
        r0, r1 = _skew(p0), _skew(p1)
        k[x0, x0] += kx                            # eq. 42
        k[x0, a0] += kx @ r0.T
        k[x0, x1] -= kx
        k[x0, a1] -= kx @ r1.T
        k[a0, a0] += ka + r0 @ kx @ r0.T           # eq. 47
        k[a0, a1] -= ka + r0 @ kx @ r1.T
        k[a0, x0] += r0 @ kx
        k[a0, x1] -= r0 @ kx
        k[x1, x0] -= kx                            # eq. 49, upper part
        k[x1, a0] -= kx @ r0.T
        k[x1, x1] += kx
        k[x1, a1] += kx @ r1.T
        k[a1, x0] -= r1 @ kx                       # eq. 54, upper part
        k[a1, a0] -= r1 @ kx @ r0.T + ka
        k[a1, x1] += r1 @ kx
        k[a1, a1] += ka + r1 @ kx @ r1.T
    for n, p1 in enumerate(TABLE5, start=1):
        kx, ka = _paper_parts(n)
        r1 = _skew(p1)
        k[x1, x1] += kx                            # eq. 49, lower part
        k[x1, a1] += kx @ r1.T
        k[a1, x1] += r1 @ kx                       # eq. 54, lower part
        k[a1, a1] += ka + r1 @ kx @ r1.T
    return k


def paper_matrices():
    checks = []
    for name, expected in zip(SYSTEMS, (_single_stage_k(), _two_stage_k(), _rafted_k())):
        got = vibiso.assemble(example(name)).stiffness
        scale = float(np.abs(expected).max())
        checks.append(Check(f"{name}: max |K_vibiso - K_paper| (N/m, N/rad, N m/rad)", 0.0,
                            float(np.abs(got - expected).max()), 1e-12, "", scale=scale))
    return checks


def inclined_static():
    kp, kr, theta = 1e7, 2.5e6, np.radians(30)
    k_v = kp * np.cos(theta) ** 2 + kr * np.sin(theta) ** 2
    delta = 10000 * G / (6 * k_v)
    (gravity,) = vibiso.solve_static(example("paper_single_stage"))
    iso = gravity.isolators[0]
    return [Check("machine sinks by W / (6 k_v)", -delta,
                  float(gravity.displacements[gravity.dof_labels.index("machine.z")]), 1e-10, "m"),
            Check("axial load k_p delta cos 30", kp * delta * np.cos(theta),
                  float(iso.axial_load), 1e-10, "N"),
            Check("shear load k_r delta sin 30", kr * delta * np.sin(theta),
                  float(abs(iso.forces[2])), 1e-10, "N")]


def weight_carried():
    checks = []
    for name in SYSTEMS:
        system = example(name)
        (gravity,) = vibiso.solve_static(system)
        checks.append(Check(f"{name}: vertical ground reaction", -system.total_mass * G,
                            float(gravity.ground_reaction[2]), 1e-10, "N"))
    return checks


def lever_rule():
    a, c, m, k = 1.0, 0.3, 800.0, 5e5
    body = vibiso.RigidBody("m", m, [50.0, 60.0, 70.0], cog=[c, 0, 0])
    isolators = tuple(vibiso.Isolator(f"I{n}", "m", [x, y, 0], [k, k, k, 0, 0, 0])
                      for n, (x, y) in enumerate([(-a, -1), (-a, 1), (a, -1), (a, 1)]))
    (gravity,) = vibiso.solve_static(vibiso.System((body,), isolators))
    w = m * G
    return [Check("mount at x = -a", w * (a - c) / (4 * a), float(gravity.isolators[0].axial_load),
                  1e-10, "N"),
            Check("mount at x = +a", w * (a + c) / (4 * a), float(gravity.isolators[2].axial_load),
                  1e-10, "N"),
            Check("pitch under the offset weight (sign: +x side sinks more)",
                  # rotation about y with z_point = z - theta x: the +x side sinks more, theta > 0
                  (w * (a + c) / (4 * a) - w * (a - c) / (4 * a)) / (k * 2 * a),
                  float(gravity.displacements[4]), 1e-9, "rad")]


def two_stage_static():
    m0, m1, k = 1000.0, 40.0, 1e6
    body = vibiso.RigidBody("m", m0, [80.0, 80.0, 80.0])
    parts = [vibiso.two_stage_isolator(f"I{n}", "m", [x, y, -0.3], [k, k, k, 1e4, 1e4, 1e4],
                                       mass=m1, inertia=[0.1, 0.1, 0.1])
             for n, (x, y) in enumerate([(-1, -1), (-1, 1), (1, -1), (1, 1)])]
    system = vibiso.System((body, *[p[0] for p in parts]), tuple(s for p in parts for s in p[1:]))
    (gravity,) = vibiso.solve_static(system)
    return [Check("upper spring carries M g / 4", m0 * G / 4,
                  float(gravity.isolator("I0.upper").axial_load), 1e-10, "N"),
            Check("lower spring carries (M / 4 + m) g", (m0 / 4 + m1) * G,
                  float(gravity.isolator("I0.lower").axial_load), 1e-10, "N")]


def one_spring():
    mass, inertia = 200.0, [10.0, 14.0, 18.0]
    k = [4e6, 1e6, 2e6, 3e4, 5e4, 7e4]          # along p = z, q = x, r = y; about them
    system = vibiso.System((vibiso.RigidBody("m", mass, inertia),),
                           (vibiso.Isolator("k", "m", [0, 0, 0], k),))
    expected = sorted(np.sqrt(np.array([k[0], k[1], k[2]]) / mass).tolist()
                      + np.sqrt(np.array([k[3], k[4], k[5]]) / [inertia[2], inertia[0],
                                                                 inertia[1]]).tolist())
    freq = vibiso.solve_modes(system).frequencies_hz
    return [Check(f"mode {n}", float(hertz(w)), float(f), 1e-12, "Hz")
            for n, (w, f) in enumerate(zip(expected, freq), start=1)]


def four_mounts():
    a, b = 0.8, 0.3
    m, ixx, iyy, izz = 500.0, 40.0, 90.0, 110.0
    kp, kq, kr, krp, krq, krr = 1e6, 2e5, 3e5, 1e3, 2e3, 3e3
    body = vibiso.RigidBody("m", m, [ixx, iyy, izz])
    system = vibiso.single_stage(body, [[a, b, 0], [a, -b, 0], [-a, b, 0], [-a, -b, 0]],
                                 [kp, kq, kr, krp, krq, krr])
    omega2 = [4 * kp / m, 4 * kq / m, 4 * kr / m, 4 * (kp * b**2 + krq) / ixx,
              4 * (kp * a**2 + krr) / iyy, 4 * (kq * b**2 + kr * a**2 + krp) / izz]
    expected = np.sort(hertz(np.sqrt(omega2)))
    freq = vibiso.solve_modes(system).frequencies_hz
    return [Check(f"mode {n}", float(e), float(f), 1e-12, "Hz")
            for n, (e, f) in enumerate(zip(expected, freq), start=1)]


def effective_mass():
    """sum_k (phi_k^T M R)^2 = R^T M R for mass-normalised shapes: the total mass and
    the rotary inertia about a point, by the parallel-axis theorem."""
    about = np.array([0.3, -0.2, 0.5])
    checks = []
    for name in SYSTEMS:
        system = example(name)
        modes = vibiso.solve_modes(system)
        mass = vibiso.assemble(system).mass
        influence, inertia = [], np.zeros((3, 3))
        for body in system.bodies:
            arm = body.cog - about
            block = np.eye(6)
            # a point at arm from the CoG: the body moves rigidly with the foundation,
            # translation u + theta x (cog - about)
            block[:3, 3:] = -np.array([[0, -arm[2], arm[1]], [arm[2], 0, -arm[0]],
                                       [-arm[1], arm[0], 0]])
            influence.append(block)
            inertia += body.inertia + body.mass * (arm @ arm * np.eye(3) - np.outer(arm, arm))
        participation = modes.shapes.T @ mass @ np.vstack(influence)
        sums = (participation**2).sum(axis=0)
        totals = [system.total_mass] * 3 + list(np.diag(inertia))
        for label, total, value in zip(("x", "y", "z", "rx", "ry", "rz"), totals, sums):
            checks.append(Check(f"{name}: {label}", float(total), float(value), 1e-10,
                                "kg" if len(label) == 1 else "kg m^2"))
    return checks


def power_balance():
    """Rigid foundation, damped isolators: power in at the load = power dissipated."""
    import dataclasses
    checks = []
    freq = np.array([2.0, 9.0, 30.0])
    for name in SYSTEMS:
        system = example(name)
        damped = tuple(dataclasses.replace(iso, loss_factor=0.15, damping=[5e3, 2.5e3, 1e3,
                                                                           0, 0, 0])
                       for iso in system.isolators)
        system = dataclasses.replace(system, isolators=damped)
        load = vibiso.PointLoad("machine", system.body("machine").cog + [0.4, -0.3, 0.2],
                                [0.2, 1.0, 0.5])
        result = vibiso.load_response(system, freq, load)
        w = angular(freq)
        vector = load.vector(system)
        power_in = 0.5 * np.real(vector[None] * np.conj(1j * w[:, None]
                                                        * result.displacements[..., 0])).sum(1)
        # result.forces is each isolator's force on body_a, -Z_e d (docs/develop.md), so the
        # power the isolators take in, Re(Z_e d conj(i w d))/2, is minus its work on d
        lost = -0.5 * np.real(result.forces[..., 0] * np.conj(1j * w[:, None, None]
                                                              * result.deflections[..., 0]))
        for f, p_in, p_lost in zip(freq, power_in, lost.sum(axis=(1, 2))):
            checks.append(Check(f"{name} at {f:g} Hz", float(p_in), float(p_lost), 1e-9, "W"))
    return checks


def series_springs():
    m, k, eta, kf, eta_f = 500.0, 2e6, 0.08, 5e6, 0.2
    body = vibiso.RigidBody("machine", m, [20.0, 30.0, 40.0])
    iso = vibiso.Isolator("I1", "machine", [0, 0, 0], [k, 1e6, 1e6, 1e4, 1e4, 1e4],
                          loss_factor=eta)
    system = vibiso.System((body,), (iso,))
    foundation = vibiso.springs_foundation(["I1"], [1e7, 1e7, kf], loss_factor=eta_f)
    freq = np.array([2.0, 9.0, 30.0])
    result = vibiso.foundation_response(system, foundation, freq, "machine.Fz")
    w = angular(freq)
    kc, kfc = k * (1 + 1j * eta), kf * (1 + 1j * eta_f)
    series = kc * kfc / (kc + kfc)
    force = series / (series - w**2 * m)
    power = 0.5 * np.real(force * np.conj(1j * w * force / kfc))
    checks = [Check(f"|F_z| on the foundation at {f:g} Hz", float(abs(e)), float(abs(g)), 1e-10,
                    "N") for f, e, g in zip(freq, force, result.component("Fz")[:, 0])]
    checks += [Check(f"power into the foundation at {f:g} Hz", float(e), float(g), 1e-10, "W")
               for f, e, g in zip(freq, power, result.total_power)]
    # insertion loss against the machine bolted to the same springs, and on a rigid one
    bolted = kfc / (kfc - w**2 * m)
    il = vibiso.insertion_loss(system, foundation, freq, "machine.Fz", measure="force")
    checks += [Check(f"insertion loss (force) at {f:g} Hz", float(e), float(g), 1e-10, "dB")
               for f, e, g in zip(freq, 20 * np.log10(np.abs(bolted / force)), il.values_db)]
    rigid = vibiso.rigid_insertion_loss(system, freq, "machine.Fz")
    checks += [Check(f"rigid-foundation insertion loss 1/|T| at {f:g} Hz", float(e), float(g),
                     1e-10, "dB")
               for f, e, g in zip(freq, 20 * np.log10(np.abs((kc - w**2 * m) / kc)),
                                  rigid.values_db)]
    return checks


def engine_order():
    m, k = 250.0, 2e6
    body = vibiso.RigidBody("m", m, [12.0, 15.0, 20.0])
    system = vibiso.System((body,), (vibiso.Isolator("k", "m", [0, 0, 0],
                                                     [k, 8e5, 1.2e6, 3e4, 4e4, 5e4]),))
    rpm = np.array([300.0, 1500.0, 2700.0])
    order = vibiso.EngineOrder(2, "m", force=[0, 0, 150.0], phase_deg=30)
    got = vibiso.order_response(system, rpm, order).response("order 2").motion("m.z")
    w = angular(2 * rpm / 60)
    expected = 150 * np.exp(1j * np.pi / 6) / (k - m * w**2)
    checks = []
    for r, e, g in zip(rpm, expected, got):
        checks.append(Check(f"|z| at {r:g} rpm (order 2)", float(abs(e)), float(abs(g)), 1e-10,
                            "m"))
        checks.append(Check(f"phase of z at {r:g} rpm", float(np.degrees(np.angle(e))),
                            float(np.degrees(np.angle(g))), 1e-10, "deg"))
    return checks


CASES = [
    Case("VM-PAP-01", "Table 6: the machine's modes", "modes of the two-stage example",
         f"the paper {PAPER}, Table 6", "examples/paper_two_stage.toml (Tables 1-3)",
         "+-0.005 Hz: the paper prints two decimals", table6_lowest),
    Case("VM-PAP-02", "Table 6: intermediate-mass group means",
         "modes of the two-stage example: the mean of each group of six",
         f"the paper {PAPER}, Table 6", "examples/paper_two_stage.toml",
         "+-0.005 Hz: two printed decimals", table6_groups),
    Case("VM-PAP-03", "Rafted z modes", "modes of the rafted example and their kinetic energy",
         f"the paper {PAPER}, text under Figure 8: modes at 6.68 and 16.87 Hz with z motion of "
         "machine and raft and 'little or no motion of other degrees-of-freedom'",
         "examples/paper_rafted.toml (Tables 1, 2, 4, 5)",
         "+-0.005 Hz on frequencies (two printed decimals); 1 % on the energy share "
         "('little or no')", rafted_z_modes),
    Case("VM-PAP-04", "High-frequency roll-off", "transmitted force: slope of Figures 9 and 10",
         f"the paper {PAPER}: -40 dB/decade single stage, -80 dB/decade two-stage above 1.5 "
         "times the highest natural frequency (after Mead 2000)",
         "the three examples, 1 N along z or 1 N m about x at the machine's CoG; "
         "summed |F_z| at 3 and 30 times the highest natural frequency",
         "1.5 dB/decade: the rule is asymptotic", roll_off),
    Case("VM-PAP-05", "Static limits of Figures 9 and 10",
         "transmitted forces at 0 Hz: the foundation carries the applied force and moment",
         "statics: with every mount pushing down, sum |F_z| = 1 N; the foundation's "
         "moment balances the 1 N m and its net vertical force is zero",
         "the three examples (moment: single and two-stage, whose points coincide)",
         "1e-9: exact in exact arithmetic", static_limits),
    Case("VM-PAP-06", "Assembled stiffness matrices", "assembly of the three examples",
         f"the paper {PAPER}, eqs. 3-9 (single stage), 16-29 (two-stage) and 39-64 (rafted), "
         "written out again here with numpy from Tables 2-5",
         "the three examples; isolators inclined +-30 deg about x (odd +, even -)",
         "1e-12 of the largest entry: the same sums in another order", paper_matrices),
    Case("VM-PAP-07", "Inclined mounts under gravity", "statics of the single-stage example",
         "closed form by symmetry: delta = W/(6 k_v), k_v = k_p cos^2 30 + k_r sin^2 30",
         "examples/paper_single_stage.toml, g = 9.81 m/s^2", "1e-10: exact", inclined_static),
    Case("VM-PAP-08", "The weight reaches the foundation", "statics of the three examples",
         "equilibrium: the ground reaction is the total weight", "the three examples",
         "1e-10: exact", weight_carried),
    Case("VM-CF-01", "Body on one spring at its CoG", "modes: six uncoupled oscillators",
         "closed form f = sqrt(k/m)/2 pi per direction (p = z, q = x, r = y)",
         "m = 200 kg, I = (10, 14, 18) kg m^2, k = (4e6, 1e6, 2e6) N/m, (3e4, 5e4, 7e4) N m/rad",
         "1e-12: exact", one_spring),
    Case("VM-CF-02", "Body on four mounts at CoG height",
         "modes: lever arms in roll, pitch and yaw",
         "closed form: bounce 4 k_p/m, roll 4 (k_p b^2 + k_rq)/I_xx, pitch 4 (k_p a^2 + "
         "k_rr)/I_yy, yaw 4 (k_q b^2 + k_r a^2 + k_rp)/I_zz",
         "m = 500 kg, I = (40, 90, 110) kg m^2, mounts at (+-0.8, +-0.3, 0) m, "
         "k = (1e6, 2e5, 3e5) N/m, (1e3, 2e3, 3e3) N m/rad", "1e-12: exact", four_mounts),
    Case("VM-CF-03", "Lever rule", "statics: mount loads and pitch under an offset CoG",
         "statics: (a -+ c)/2a of the weight on each side; pitch = difference of "
         "deflections / span, positive about y when the +x side sinks more",
         "m = 800 kg with CoG at x = 0.3 m; four vertical mounts k = 5e5 N/m at (+-1, +-1, 0) m",
         "1e-10 / 1e-9: exact", lever_rule),
    Case("VM-CF-04", "Two-stage mount statics", "statics: both springs of a two-stage mount",
         "equilibrium: the lower spring also carries the intermediate mass",
         "M = 1000 kg on four two-stage mounts, intermediate mass 40 kg, k = 1e6 N/m",
         "1e-10: exact", two_stage_static),
    Case("VM-CF-05", "Effective modal mass sum rules",
         "modes: mass normalisation and completeness (effective masses from the mode shapes)",
         "sum over all modes of (phi^T M R)^2 = R^T M R: the total mass, and the rotary "
         "inertia about a point by the parallel-axis theorem (e.g. A. K. Chopra, *Dynamics of "
         "Structures*, on effective modal masses)",
         "the three examples; rotations about (0.3, -0.2, 0.5) m", "1e-10: exact",
         effective_mass),
    Case("VM-CF-06", "Power balance, rigid foundation",
         "damped response to a point load: energy conservation",
         "power in at the load, Re(F* v)/2, equals the power the isolators dissipate, "
         "Re(f* d')/2 summed",
         "the three examples with eta = 0.15 and viscous (5e3, 2.5e3, 1e3) N s/m on every "
         "isolator; a load (0.2, 1, 0.5) N at (0.4, -0.3, 0.2) m from the machine's CoG; 2, 9, "
         "30 Hz", "1e-9: exact in exact arithmetic", power_balance),
    Case("VM-CF-07", "Mass on two springs in series (flexible foundation)",
         "foundation coupling: transmitted force, power into a lossy spring foundation and "
         "insertion losses",
         "closed form: the series spring k k_f/(k + k_f), each complex",
         "m = 500 kg, k = 2e6 N/m (eta 0.08) on k_f = 5e6 N/m (eta 0.2); insertion loss "
         "against the machine bolted to the same springs, 20 log10 |k_f/(k_f - w^2 m)| / "
         "|F_T|, and on a rigid foundation 1/|T| = |(k - w^2 m)/k|", "1e-10: exact",
         series_springs),
    Case("VM-CF-08", "Engine order on an oscillator",
         "engine-order excitation: amplitude and phase against shaft speed",
         "closed form: z = F e^{i phi} / (k - m (2 pi n rpm/60)^2) for order n",
         "m = 250 kg, k = 2e6 N/m at the CoG; order 2, F_z = 150 N, phase 30 deg; 300 rpm "
         "(below the 14.2 Hz mode), 1500 and 2700 rpm (above)", "1e-10: exact", engine_order),
]
