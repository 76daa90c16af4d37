"""Published cases: textbook examples and classical published results.

Each reference is computed here, by hand-written formulas, from the data and
the closed form of the cited source; nothing is taken from vibiso's output.
Where a source's example is symbolic (k, m) the case picks numbers and says so.
"""

from __future__ import annotations

import numpy as np
import scipy.optimize

import vibiso

from ..analysis.foundation import receptance_at
from ..model.units import angular, hertz
from .case import Case, Check
from .models import hz, mode_in, oscillator

G = 9.81

# --- vehicle bounce and pitch ------------------------------------------------


def _car(mass, j_pitch, front, rear, k_front, k_rear, half_track=0.75):
    """A car body on a front and a rear spring, each split into a left and right half.

    Front axle at x = +front, rear at x = -rear (lengths in any consistent
    unit). The halves at y = +-half_track give roll stiffness; pitch is ry.
    """
    body = vibiso.RigidBody("car", mass, [0.6 * j_pitch, j_pitch, 1.2 * j_pitch])
    isolators = []
    for name, x, k in (("front", front, k_front), ("rear", -rear, k_rear)):
        for side, y in (("L", half_track), ("R", -half_track)):
            # vertical k/2 per half; lateral springs keep x, y, rz from being free
            isolators.append(vibiso.Isolator(f"{name}{side}", "car", [x, y, 0.0],
                                             [k / 2, k / 8, k / 8, 0, 0, 0]))
    return vibiso.System((body,), tuple(isolators))


def _bounce_pitch(mass, j, front, rear, kf, kr):
    """Closed form: m z'' + (kf + kr) z - (kf a - kr b) th = 0, J th'' - (kf a - kr b) z
    + (kf a^2 + kr b^2) th = 0 with th the rotation about y (a point at +x moves
    by z - x th).  Returns omega^2 (ascending) and the signed node positions x = z / th."""
    k = np.array([[kf + kr, -(kf * front - kr * rear)],
                  [-(kf * front - kr * rear), kf * front**2 + kr * rear**2]])
    a, b = mass * j, -(k[0, 0] * j + k[1, 1] * mass)
    c = k[0, 0] * k[1, 1] - k[0, 1] ** 2
    w2 = np.sort([(-b - s * np.sqrt(b * b - 4 * a * c)) / (2 * a) for s in (1, -1)])
    nodes = [(k[1, 1] - j * w) / -k[0, 1] for w in w2]   # z/th from the pitch row
    return w2, nodes


def _car_checks(mass, j, front, rear, kf, kr, length_unit):
    w2, nodes = _bounce_pitch(mass, j, front, rear, kf, kr)
    system = _car(mass, j, front, rear, kf, kr)
    modes = vibiso.solve_modes(system)
    found = mode_in(modes, ["car.z", "car.ry"])
    checks = []
    for n, (k, w, node) in enumerate(zip(found, w2, nodes), start=1):
        checks.append(Check(f"omega_{n} (mode {k + 1})", float(np.sqrt(w)),
                            float(angular(modes.frequencies_hz[k])), 1e-10, "rad/s"))
        shape = modes.shape(k, "car")
        checks.append(Check(f"node of mode {n}, x = z / theta_y (+ = towards the front)",
                            float(node), float(shape[2] / shape[4]), 1e-9, length_unit))
    return checks


def thomson_car():
    # W = 3220 lb (m = W / 32.2 = 100 slug), radius of gyration 4 ft
    return _car_checks(100.0, 100.0 * 4.0**2, 4.5, 5.5, 2400.0, 2600.0, "ft")


def rao_car():
    return _car_checks(1000.0, 1000.0 * 0.9**2, 1.0, 1.5, 18e3, 22e3, "m")


# --- two masses, three springs -------------------------------------------------


def thomson_two_mass():
    m, k = 100.0, 1e5
    bodies = (vibiso.RigidBody("m1", m, [1.0, 1.0, 1.0], cog=[0, 0, 0]),
              vibiso.RigidBody("m2", 2 * m, [2.0, 2.0, 2.0], cog=[0, 0, 1.0]))
    stiff = [k, 5 * k, 6 * k, 1e3 * k, 1e3 * k, 1e3 * k]
    isolators = (vibiso.Isolator("k1", "m1", [0, 0, -0.5], stiff),
                 vibiso.Isolator("k2", "m2", [0, 0, 0.5], stiff, body_b="m1",
                                 point_b=[0, 0, 0.5]),
                 vibiso.Isolator("k3", "m2", [0, 0, 1.5], stiff))
    modes = vibiso.solve_modes(vibiso.System(bodies, isolators))
    found = mode_in(modes, ["m1.z", "m2.z"])
    checks = []
    for n, (j, lam) in enumerate(zip(found, [(3 - np.sqrt(3)) / 2, (3 + np.sqrt(3)) / 2]),
                                 start=1):
        w = angular(modes.frequencies_hz[j])
        checks.append(Check(f"omega_{n}^2 m / k", float(lam), float(w**2 * m / k), 1e-10))
        # (2 - lam) x1 = x2 from m1's row
        x1, x2 = modes.shape(j, "m1")[2], modes.shape(j, "m2")[2]
        checks.append(Check(f"mode {n} amplitude ratio x1 / x2", float(1 / (2 - lam)),
                            float(x1 / x2), 1e-9))
    return checks


# --- vibration absorbers (Den Hartog) -------------------------------------------


def _absorber(big_m, k1, small_m, k2, c2=0.0):
    main = vibiso.RigidBody("main", big_m, [100.0, 100.0, 100.0])
    absorber = vibiso.RigidBody("absorber", small_m, [1.0, 1.0, 1.0], cog=[0, 0, 1.0])
    isolators = (
        vibiso.Isolator("k1", "main", [0, 0, 0], [k1, 4 * k1, 5 * k1, 9 * k1, 9 * k1, 9 * k1]),
        vibiso.Isolator("k2", "absorber", [0, 0, 0.5], [k2, 3 * k2, 3.5 * k2, 7 * k2, 7 * k2,
                                                        7 * k2],
                        body_b="main", point_b=[0, 0, 0.5], damping=[c2, 0, 0, 0, 0, 0]))
    return vibiso.System((main, absorber), isolators)


def den_hartog_undamped_absorber():
    big_m, mu, fn = 1000.0, 0.2, 10.0
    wn = angular(fn)
    k1, small_m = big_m * wn**2, mu * big_m
    k2 = small_m * wn**2                       # tuned: omega_a = omega_n
    system = _absorber(big_m, k1, small_m, k2)
    h = vibiso.frf(system, [fn], ["main.Fz"], ["main.z", "absorber.z"]).values[0, :, 0]
    modes = vibiso.solve_modes(system)
    found = mode_in(modes, ["main.z", "absorber.z"])
    ratios = [1 + mu / 2 - np.sqrt(mu + mu**2 / 4), 1 + mu / 2 + np.sqrt(mu + mu**2 / 4)]
    checks = [Check(f"(omega_{n} / omega_n)^2", float(r),
                    float((modes.frequencies_hz[j] / fn) ** 2), 1e-10)
              for n, (j, r) in enumerate(zip(found, ratios), start=1)]
    checks += [
        Check("main mass at omega = omega_a: |x1| k1 / F", 0.0, float(abs(h[0]) * k1), 1e-9,
              scale=1.0),
        Check("absorber at omega = omega_a: x2 k2 / F", -1.0, float((h[1] * k2).real), 1e-9),
    ]
    return checks


def den_hartog_damped_absorber():
    big_m, mu, fn = 1000.0, 0.25, 10.0
    wn = angular(fn)
    k1, small_m = big_m * wn**2, mu * big_m
    f = 1 / (1 + mu)                            # optimum tuning
    k2 = small_m * (f * wn) ** 2
    # fixed points: g^4 - 2 g^2 (1 + f^2 + mu f^2) / (2 + mu) + 2 f^2 / (2 + mu) = 0
    p = 2 * (1 + f**2 + mu * f**2) / (2 + mu)
    q = 2 * f**2 / (2 + mu)
    g2 = [(p - np.sqrt(p * p - 4 * q)) / 2, (p + np.sqrt(p * p - 4 * q)) / 2]
    height = np.sqrt(1 + 2 / mu)
    checks = []
    for zeta in (0.05, 0.4):                    # c = 2 zeta m omega_n: any damping
        system = _absorber(big_m, k1, small_m, k2, c2=2 * zeta * small_m * wn)
        freq = fn * np.sqrt(g2)
        x1 = vibiso.frf(system, freq, ["main.Fz"], ["main.z"]).values[:, 0, 0]
        for name, value in zip("PQ", np.abs(x1) * k1):
            checks.append(Check(f"x1 / x_st at fixed point {name}, damping ratio {zeta}",
                                float(height), float(value), 1e-9))
    return checks


# --- single degree of freedom ----------------------------------------------------


def viscous_peak():
    m, k = 100.0, 4e5
    fn = hz(np.sqrt(k / m))
    checks = []
    for zeta in (0.05, 0.2):
        system = oscillator(m, k, c=2 * zeta * np.sqrt(k * m))

        def amplification(f, system=system):
            return float(abs(vibiso.frf(system, [f], ["m.Fz"], ["m.z"]).values[0, 0, 0]) * k)

        checks.append(Check(f"|x k / F| at r = 1, zeta = {zeta}", 1 / (2 * zeta),
                            amplification(fn), 1e-10))
        best = scipy.optimize.minimize_scalar(lambda f: -amplification(f),
                                              bounds=(0.5 * fn, 1.2 * fn), method="bounded",
                                              options={"xatol": 1e-9 * fn})
        checks.append(Check(f"peak |x k / F|, zeta = {zeta}",
                            1 / (2 * zeta * np.sqrt(1 - zeta**2)), -best.fun, 1e-10))
        checks.append(Check(f"peak frequency ratio r, zeta = {zeta}",
                            float(np.sqrt(1 - 2 * zeta**2)), best.x / fn, 1e-6))
    return checks


def _transmissibility(r, zeta):
    return np.sqrt((1 + (2 * zeta * r) ** 2) / ((1 - r * r) ** 2 + (2 * zeta * r) ** 2))


def viscous_transmissibility():
    m, k, zeta = 250.0, 1e6, 0.1
    fn = hz(np.sqrt(k / m))
    system = oscillator(m, k, c=2 * zeta * np.sqrt(k * m))
    ratios = np.array([0.5, np.sqrt(2.0), 3.0, 10.0])
    t = vibiso.transmitted_forces(system, ratios * fn, "m.Fz").component("Fz")[:, 0]
    return [Check(f"|F_T / F| at r = {r:.4g}", float(_transmissibility(r, zeta)), float(abs(v)),
                  1e-10) for r, v in zip(ratios, t)]


def hysteretic():
    m, k, eta = 250.0, 1e6, 0.1
    fn = hz(np.sqrt(k / m))
    system = oscillator(m, k, eta=eta)
    h = vibiso.frf(system, [fn], ["m.Fz"], ["m.z"]).values[0, 0, 0]
    ratios = np.array([2.0, 5.0])
    t = vibiso.transmitted_forces(system, ratios * fn, "m.Fz").component("Fz")[:, 0]
    checks = [Check("|x k / F| at resonance", 1 / eta, float(abs(h) * k), 1e-10),
              Check("phase of x / F at resonance", -90.0, float(np.degrees(np.angle(h))), 1e-10,
                    "deg")]
    checks += [Check(f"|F_T / F| at r = {r:g}",
                     float(np.sqrt((1 + eta**2) / ((1 - r * r) ** 2 + eta**2))), float(abs(v)),
                     1e-10) for r, v in zip(ratios, t)]
    return checks


def base_excitation():
    m, k, zeta = 250.0, 1e6, 0.15
    fn = hz(np.sqrt(k / m))
    system = oscillator(m, k, c=2 * zeta * np.sqrt(k * m))
    ratios = np.array([0.5, 1.0, 2.5])
    t = vibiso.acceleration_transmissibility(system, ratios * fn)
    absolute = np.abs(t.motion("m.z", "ground.z", kind="acceleration"))
    # deflection per unit ground acceleration; ground displacement is -a / w^2
    w = angular(ratios * fn)
    relative = np.abs(t.deflection("k", "ground.z")[:, 0]) * w**2
    checks = [Check(f"|X / Y| at r = {r:g}", float(_transmissibility(r, zeta)), float(v), 1e-10)
              for r, v in zip(ratios, absolute)]
    checks += [Check(f"|Z / Y| (relative) at r = {r:g}",
                     float(r * r / np.sqrt((1 - r * r) ** 2 + (2 * zeta * r) ** 2)), float(v),
                     1e-10) for r, v in zip(ratios, relative)]
    return checks


def rotating_unbalance():
    m, k, zeta, me = 300.0, 1.2e6, 0.1, 0.05
    fn = hz(np.sqrt(k / m))
    system = oscillator(m, k, c=2 * zeta * np.sqrt(k * m))
    ratios = np.array([0.5, 1.0, 3.0])
    result = vibiso.unbalance_response(
        system, 60 * fn * ratios, vibiso.Unbalance("m", [0, 0, 0], [1, 0, 0], me))
    z = np.abs(result.motion("m.z"))
    return [Check(f"M X / (m e) at r = {r:g}",
                  float(r * r / np.sqrt((1 - r * r) ** 2 + (2 * zeta * r) ** 2)),
                  float(v * m / me), 1e-10) for r, v in zip(ratios, z)]


def static_deflection_rule():
    m, delta = 800.0, 0.005
    k = m * G / (4 * delta)
    body = vibiso.RigidBody("m", m, [60.0, 80.0, 100.0])
    isolators = tuple(vibiso.Isolator(f"I{n}", "m", [x, y, 0.0], [k, k / 3, k / 3, 0, 0, 0])
                      for n, (x, y) in enumerate([(0.5, 0.4), (0.5, -0.4), (-0.5, 0.4),
                                                  (-0.5, -0.4)]))
    system = vibiso.System((body,), isolators)
    modes = vibiso.solve_modes(system)
    (bounce,) = mode_in(modes, ["m.z"])
    (gravity,) = vibiso.solve_static(system)
    return [Check("static deflection", delta, float(-gravity.displacements[2]), 1e-10, "m"),
            Check("bounce frequency", float(hertz(np.sqrt(G / delta))),
                  float(modes.frequencies_hz[bounce]), 1e-10, "Hz")]


def torsion():
    shear, d, length = 79.3e9, 0.05, 1.2
    kt = shear * np.pi * d**4 / 32 / length
    j1, j2 = 8.0, 3.0
    lateral = [1e7, 1e7, 1e7, 0.0, 1e6, 1e6]

    def shaft(name, body, at, k, body_b=vibiso.GROUND):
        stiffness = list(lateral)
        stiffness[3] = k                       # about p = z, the shaft axis
        return vibiso.Isolator(name, body, at, stiffness, body_b=body_b, point_b=at)

    disc = vibiso.RigidBody("disc", 50.0, [j1 / 2 + 1, j1 / 2 + 1, j1])
    one = vibiso.solve_modes(vibiso.System((disc,), (shaft("shaft", "disc", [0, 0, 0], kt),)))
    (k,) = mode_in(one, ["disc.rz"])
    checks = [Check("disc on a clamped shaft: f = sqrt(G Ip / (L J)) / 2 pi",
                    float(hz(np.sqrt(kt / j1))), float(one.frequencies_hz[k]), 1e-10, "Hz")]
    # two discs: clamped - kt - J1 - kt2 - J2
    kt2 = 0.6 * kt
    second = vibiso.RigidBody("disc2", 20.0, [j2 / 2 + 1, j2 / 2 + 1, j2], cog=[0, 0, 1.0])
    two = vibiso.solve_modes(vibiso.System((disc, second), (shaft("shaft1", "disc", [0, 0, -0.5],
                                                                  kt),
                                         shaft("shaft2", "disc2", [0, 0, 0.5], kt2,
                                               body_b="disc"))))
    a, b = j1 * j2, -((kt + kt2) * j2 + kt2 * j1)
    c = kt * kt2
    w2 = sorted((-b - s * np.sqrt(b * b - 4 * a * c)) / (2 * a) for s in (1, -1))
    found = mode_in(two, ["disc.rz", "disc2.rz"])
    checks += [Check(f"two discs: torsional mode {n}", float(hz(np.sqrt(w))),
                     float(two.frequencies_hz[j]), 1e-10, "Hz")
               for n, (j, w) in enumerate(zip(found, w2), start=1)]
    return checks


def rocking():
    """Mounts a height h below the CoG couple x and ry; closed form of the 2x2 problem."""
    m, iyy, kx, kz, b, h = 2000.0, 600.0, 4e5, 1e6, 0.6, -0.4
    body = vibiso.RigidBody("m", m, [500.0, iyy, 700.0])
    isolators = tuple(vibiso.Isolator(f"I{n}", "m", [x, y, h], [kz, kx, kx, 0, 0, 0])
                      for n, (x, y) in enumerate([(b, 0.5), (b, -0.5), (-b, 0.5), (-b, -0.5)]))
    modes = vibiso.solve_modes(vibiso.System((body,), isolators))
    # a mount point moves x + theta h along x and z - theta x along z (right-hand rule)
    kk = 4 * np.array([[kx, kx * h], [kx * h, kx * h * h + kz * b * b]])
    w2 = np.linalg.eigvals(np.linalg.solve(np.diag([m, iyy]), kk)).real
    order = np.argsort(w2)
    found = mode_in(modes, ["m.x", "m.ry"])
    checks = []
    for n, (j, w) in enumerate(zip(found, w2[order]), start=1):
        checks.append(Check(f"coupled x-ry mode {n}", float(hz(np.sqrt(w))),
                            float(modes.frequencies_hz[j]), 1e-10, "Hz"))
        # height above the CoG of the line that does not move along x: x + theta z_c = 0
        zc = kk[0, 1] / (kk[0, 0] - m * w)   # = -x / theta from the x row
        shape = modes.shape(j, "m")
        checks.append(Check(f"mode {n}: height of its centre of rotation above the CoG",
                            float(zc), float(-shape[0] / shape[4]), 1e-9, "m"))
    return checks


def miles():
    m, k, zeta, s = 50.0, 2e5, 0.02, 0.04
    fn = hz(np.sqrt(k / m))
    q = 1 / (2 * zeta)
    system = oscillator(m, k, c=2 * zeta * np.sqrt(k * m))
    freq = np.geomspace(fn / 200, fn * 200, 40001)
    result = vibiso.random_response(system, freq, s,
                                    vibiso.BaseMotion(acceleration=[0, 0, 1, 0, 0, 0]))
    a_miles = np.sqrt(np.pi / 2 * fn * q * s)
    wn = angular(fn)
    return [
        Check("RMS acceleration, Miles sqrt(pi/2 f_n Q S)", float(a_miles),
              result.motion_rms("m.z", "acceleration"), 0.01, "m/s^2"),
        Check("RMS acceleration, exact viscous sqrt(pi/2 f_n (Q + 1/Q) S)",
              float(np.sqrt(np.pi / 2 * fn * (q + 1 / q) * s)),
              result.motion_rms("m.z", "acceleration"), 1e-3, "m/s^2"),
        Check("RMS relative displacement, Miles / omega_n^2", float(a_miles / wn**2),
              float(result.deflection_rms("k")[0]), 1e-3, "m"),
    ]


def white_force():
    m, k, c, s = 120.0, 8e5, 1500.0, 9.0
    fn = hz(np.sqrt(k / m))
    system = oscillator(m, k, c=c)
    freq = np.geomspace(fn / 300, fn * 100, 40001)
    result = vibiso.random_response(system, freq, s, vibiso.PointLoad("m", [0, 0, 0], [0, 0, 1]))
    return [Check("RMS displacement sqrt(G / (4 k c))", float(np.sqrt(s / (4 * k * c))),
                  result.motion_rms("m.z"), 1e-3, "m")]


def plate_mobility():
    h, e, rho, nu = 0.01, 210e9, 7850.0, 0.3
    bending = e * h**3 / (12 * (1 - nu**2))
    y = 1 / (8 * np.sqrt(bending * rho * h))
    plate = vibiso.plate_foundation(["I1"], h, e, rho, nu)
    freq = np.array([10.0, 1000.0])
    mobility = receptance_at(plate, freq)[:, 2, 2] * 1j * angular(freq)
    return [Check(f"point mobility at {f:g} Hz (real)", float(y), float(v.real), 1e-12, "m/(N s)")
            for f, v in zip(freq, mobility)] + [
        Check(f"point mobility at {freq[0]:g} Hz, imaginary part", 0.0, float(mobility[0].imag),
              1e-12, "m/(N s)", scale=float(y))]


def two_stage_uniaxial():
    m0, m1, k1, k2, eta1, eta2 = 1000.0, 80.0, 2e6, 5e6, 0.1, 0.2
    body = vibiso.RigidBody("m0", m0, [5.0, 5.0, 5.0])
    mass, up, low = vibiso.two_stage_isolator(
        "I", "m0", [0, 0, 0], [k1, 1e5, 1e5, 1e3, 1e3, 1e3], mass=m1, inertia=[0.1, 0.1, 0.1],
        loss_factor=eta1, lower_stiffness=[k2, 1e5, 1e5, 1e3, 1e3, 1e3], lower_loss_factor=eta2)
    system = vibiso.System((body, mass), (up, low))
    f = np.array([3.0, 40.0, 400.0])
    w = angular(f)
    c1, c2 = k1 * (1 + 1j * eta1), k2 * (1 + 1j * eta2)
    expected = np.abs(c1 * c2 / ((c1 - w**2 * m0) * (c1 + c2 - w**2 * m1) - c1**2))
    got = np.abs(vibiso.transmitted_forces(system, f, "m0.Fz").component("Fz")[:, 0])
    high = np.array([2000.0, 20000.0])
    t = np.abs(vibiso.transmitted_forces(system, high, "m0.Fz").component("Fz")[:, 0])
    return [Check(f"|F_T / F| at {fr:g} Hz", float(e), float(g), 1e-10)
            for fr, e, g in zip(f, expected, got)] + [
        Check("slope 2-20 kHz", -80.0, float(20 * np.log10(t[1] / t[0])), 1e-3, "dB/decade")]


CASES = [
    Case("VM-PUB-01", "Car bounce and pitch (Thomson & Dahleh)",
         "modes: coupled bounce-pitch frequencies and signed node positions of a body on two "
         "springs (lever arms, rotation sign)",
         "Data of the automobile example in W. T. Thomson and M. D. Dahleh, *Theory of Vibration "
         "with Applications*, 5th ed., Prentice Hall 1998, Sec. 5.3 (coordinate coupling). "
         "Reference: the closed-form roots of the example's 2x2 frequency equation, solved here",
         "W = 3220 lb (m = 100 slug), radius of gyration 4 ft (J = 1600 slug ft^2); front "
         "spring k1 = 2400 lb/ft at l1 = 4.5 ft ahead of the CoG, rear spring k2 = 2600 lb/ft "
         "at l2 = 5.5 ft behind, springs at CoG height (each split into two halves 0.75 ft "
         "either side for roll; lateral k/8, which does not touch bounce and pitch)",
         "1e-10 on frequencies and 1e-9 on node positions: both sides are exact closed forms "
         "in double precision", thomson_car, published=True),
    Case("VM-PUB-02", "Car bounce and pitch (Rao)",
         "modes: coupled bounce-pitch frequencies and signed node positions",
         "Data of the automobile pitch-and-bounce example in S. S. Rao, *Mechanical "
         "Vibrations*, 5th ed., Prentice Hall 2011, Ch. 5 (two-degree-of-freedom systems, "
         "coordinate coupling). Reference: the closed-form 2x2 frequency equation, solved here",
         "m = 1000 kg, radius of gyration 0.9 m (J = 810 kg m^2), front axle l1 = 1.0 m, rear "
         "l2 = 1.5 m from the CoG, k_f = 18 kN/m, k_r = 22 kN/m",
         "1e-10 / 1e-9: exact closed forms", rao_car, published=True),
    Case("VM-PUB-03", "Two masses, three springs (Thomson & Dahleh)",
         "modes: natural frequencies and amplitude ratios of bodies joined by an isolator "
         "between them",
         "Thomson & Dahleh, 5th ed., Sec. 5.1 (normal mode analysis): masses m and 2m between "
         "three springs k, omega^2 = (3 -+ sqrt 3)/2 k/m = 0.634 and 2.366 k/m, "
         "x1/x2 = 1/(2 - omega^2 m/k)",
         "m = 100 kg, k = 1e5 N/m (the book's example is symbolic); ground - k - m - k - 2m - "
         "k - ground along z",
         "1e-10 / 1e-9: exact closed forms", thomson_two_mass, published=True),
    Case("VM-PUB-04", "Undamped dynamic absorber (Den Hartog)",
         "FRF and modes of two bodies: the anti-resonance of the main mass and the two natural "
         "frequencies of a tuned absorber",
         "J. P. Den Hartog, *Mechanical Vibrations*, 4th ed., McGraw-Hill 1956 (Dover 1985), "
         "Ch. 3, the undamped dynamic vibration absorber: at omega = omega_a the main mass "
         "stands still and x2 = -F/k2; tuned, (omega/omega_n)^2 = 1 + mu/2 -+ sqrt(mu + mu^2/4)",
         "main mass M = 1000 kg on k1 = M (2 pi 10 Hz)^2; absorber m = mu M, mu = 0.2, "
         "k2 = m (2 pi 10 Hz)^2",
         "1e-10 on frequencies, 1e-9 on the FRF (the anti-resonance is an exact zero)",
         den_hartog_undamped_absorber, published=True),
    Case("VM-PUB-05", "Damped absorber fixed points (Den Hartog)",
         "FRF with viscous damping between two bodies: the damping-independent fixed points",
         "Den Hartog, *Mechanical Vibrations*, 4th ed., Ch. 3, the damped vibration absorber: "
         "with tuning f = 1/(1 + mu) both fixed points P, Q, at the roots g^2 of "
         "g^4 - 2 g^2 (1 + f^2 + mu f^2)/(2 + mu) + 2 f^2/(2 + mu) = 0, have "
         "x1/x_st = sqrt(1 + 2/mu) whatever the damping",
         "M = 1000 kg, k1 = M (2 pi 10 Hz)^2, mu = 0.25, k2 = mu M (f 2 pi 10 Hz)^2, "
         "c = 2 zeta mu M (2 pi 10 Hz) with zeta = 0.05 and 0.4",
         "1e-9: the fixed-point property is exact", den_hartog_damped_absorber, published=True),
    Case("VM-PUB-06", "Viscous SDOF at resonance",
         "FRF with viscous damping: dynamic magnification at resonance and at its peak",
         "Closed forms from Rao, *Mechanical Vibrations*, 5th ed., Ch. 3 (response of a damped "
         "system under harmonic force) and Thomson & Dahleh, 5th ed., Ch. 3: "
         "|X k/F| = 1/(2 zeta) at r = 1, peak "
         "1/(2 zeta sqrt(1 - zeta^2)) at r = sqrt(1 - 2 zeta^2)",
         "m = 100 kg, k = 4e5 N/m, c = 2 zeta sqrt(k m), zeta = 0.05 and 0.2",
         "1e-10 on magnitudes (exact); 1e-6 on the peak's frequency, which a bounded scalar "
         "search finds only to about sqrt(machine epsilon) on a flat maximum",
         viscous_peak, published=True),
    Case("VM-PUB-07", "Force transmissibility, viscous",
         "transmitted force to a rigid foundation with viscous damping",
         "Closed form from Rao, 5th ed., Ch. 9 (vibration isolation) and Thomson & Dahleh, "
         "5th ed., Ch. 3 (vibration isolation): "
         "T = sqrt((1 + (2 zeta r)^2) / ((1 - r^2)^2 + (2 zeta r)^2)); T = 1 at r = sqrt 2 for "
         "any damping",
         "m = 250 kg, k = 1e6 N/m, zeta = 0.1; r = 0.5, sqrt 2, 3, 10",
         "1e-10: exact closed form", viscous_transmissibility, published=True),
    Case("VM-PUB-08", "Hysteretic (loss-factor) damping",
         "FRF and transmitted force with structural damping K(1 + i eta): resonant amplitude, "
         "its phase (the sign convention), and transmissibility",
         "Closed forms for complex stiffness from C. M. Harris and A. G. Piersol (eds.), "
         "*Harris' Shock and Vibration Handbook*, 5th ed., McGraw-Hill 2002, Ch. 30 (theory of "
         "vibration isolation) and J. C. Snowdon, *Vibration and Shock in Damped Mechanical "
         "Systems*, Wiley 1968: X k/F = 1/(i eta) at r = 1 (phase -90 deg with e^{i omega t}), "
         "T = sqrt((1 + eta^2) / ((1 - r^2)^2 + eta^2))",
         "m = 250 kg, k = 1e6 N/m, eta = 0.1; r = 1, 2, 5",
         "1e-10: exact closed forms", hysteretic, published=True),
    Case("VM-PUB-09", "Base excitation",
         "base motion: absolute displacement transmissibility and relative (isolator) motion",
         "Closed forms from Rao, 5th ed., Ch. 3 (response of a damped system under the "
         "harmonic motion of the base, and its relative motion): "
         "X/Y = sqrt((1 + (2 zeta r)^2) / ((1 - r^2)^2 + (2 zeta r)^2)), "
         "Z/Y = r^2 / sqrt((1 - r^2)^2 + (2 zeta r)^2)",
         "m = 250 kg, k = 1e6 N/m, zeta = 0.15; r = 0.5, 1, 2.5; unit vertical base "
         "acceleration", "1e-10: exact closed forms", base_excitation, published=True),
    Case("VM-PUB-10", "Rotating unbalance",
         "unbalance excitation: response of a spring-mounted machine to a rotating unbalance",
         "Closed form from Rao, 5th ed., Ch. 3 (response of a damped system under rotating "
         "unbalance): "
         "M X/(m e) = r^2 / sqrt((1 - r^2)^2 + (2 zeta r)^2)",
         "M = 300 kg, k = 1.2e6 N/m, zeta = 0.1, m e = 0.05 kg m about a shaft along x through "
         "the CoG; r = 0.5, 1, 3",
         "1e-10: exact closed form", rotating_unbalance, published=True),
    Case("VM-PUB-11", "Static deflection and natural frequency",
         "statics and modes: the isolator-selection rule f_n = sqrt(g / delta_st) / 2 pi",
         "Closed form from Harris' Shock and Vibration Handbook, 5th ed., Ch. 30 (and Rao, 5th "
         "ed., Ch. 2): a mass on linear springs has f_n = (1/2 pi) sqrt(g/delta_st); "
         "delta_st = W/(4k) by equilibrium",
         "m = 800 kg on four vertical mounts at (+-0.5, +-0.4, 0) m, each k = m g/(4 x 5 mm), "
         "g = 9.81 m/s^2", "1e-10: exact", static_deflection_rule, published=True),
    Case("VM-PUB-12", "Torsional spring-inertia systems",
         "modes: rotational stiffness about the isolator's axis; one and two discs on a shaft",
         "Closed forms from Rao, 5th ed., Ch. 2 (free vibration of an undamped torsional "
         "system: k_t = G I_p / L, I_p = pi d^4 / 32) and Ch. 5 (torsional system)",
         "steel shaft G = 79.3 GPa, d = 50 mm, L = 1.2 m (k_t = G pi d^4 / 32 / L); "
         "J1 = 8 kg m^2; "
         "second disc J2 = 3 kg m^2 on a shaft of 0.6 k_t",
         "1e-10: exact closed forms", torsion, published=True),
    Case("VM-PUB-13", "Coupled horizontal-rocking modes",
         "modes: lever arm of mounts below the CoG; frequencies and the signed height of each "
         "mode's centre of rotation",
         "The coupled translation-rocking modes of a body on isolators below its CoG, Harris' "
         "Shock and Vibration Handbook, 5th ed., Ch. 30; the 2x2 equations of motion are written "
         "here from the right-hand rule (a mount at height h moves x + theta_y h)",
         "m = 2000 kg, I_yy = 600 kg m^2; four mounts at (+-0.6, +-0.5, -0.4) m, k_z = 1e6 N/m, "
         "k_x = k_y = 4e5 N/m",
         "1e-10 / 1e-9: exact closed forms", rocking, published=True),
    Case("VM-PUB-14", "Miles' equation",
         "random base vibration: RMS acceleration and relative displacement under white noise",
         "J. W. Miles, On structural fatigue under random loading, *J. Aeronautical Sciences* "
         "21 (11), 753-762, 1954: a_rms = sqrt(pi/2 f_n Q S); the exact viscous integral "
         "pi/2 f_n (Q + 1/Q) S, and z_rms = a_rms(Miles) / omega_n^2 (exact)",
         "m = 50 kg, k = 2e5 N/m, zeta = 0.02 (Q = 25), S = 0.04 (m/s^2)^2/Hz one-sided; "
         "40001 log-spaced points from f_n/200 to 200 f_n",
         "1 % for Miles (it drops 1/Q against Q, 0.16 % here); 1e-3 for the exact integrals "
         "(trapezoidal rule on the grid and the truncated tails)", miles, published=True),
    Case("VM-PUB-15", "White-noise force on an oscillator",
         "random force: RMS displacement",
         "D. E. Newland, *An Introduction to Random Vibrations, Spectral and Wavelet "
         "Analysis*, 3rd ed., Longman 1993, Ch. 7, and S. H. Crandall and W. D. Mark, *Random "
         "Vibration in Mechanical Systems*, Academic Press 1963: E[x^2] = pi S0/(k c) for a "
         "two-sided S0 per rad/s, which is G/(4 k c) for a one-sided G per Hz",
         "m = 120 kg, k = 8e5 N/m, c = 1500 N s/m, G = 9 N^2/Hz",
         "1e-3: trapezoidal rule on the grid", white_force, published=True),
    Case("VM-PUB-16", "Infinite plate point mobility",
         "flexible foundation: the infinite plate's point mobility",
         "L. Cremer, M. Heckl and B. A. T. Petersson, *Structure-Borne Sound*, 3rd ed., "
         "Springer 2005: Y = 1/(8 sqrt(B m'')), B = E h^3 / (12 (1 - nu^2)), real and "
         "frequency-independent",
         "steel h = 10 mm, E = 210 GPa, rho = 7850 kg/m^3, nu = 0.3",
         "1e-12: exact", plate_mobility, published=True),
    Case("VM-PUB-17", "Uniaxial two-stage isolator",
         "two-stage isolator with loss factors: transmissibility and the -80 dB/decade roll-off",
         "The uniaxial two-stage system of L. L. Beranek and I. L. Ver (eds.), *Noise and "
         "Vibration Control Engineering*, Wiley 1992 (the paper's Figure 4b): "
         "T = c1 c2 / ((c1 - w^2 m0)(c1 + c2 - w^2 m1) - c1^2), c = k(1 + i eta), "
         "falling as w^-4 (Mead, *Passive Vibration Control*, Wiley 2000)",
         "m0 = 1000 kg, m1 = 80 kg, k1 = 2e6 N/m (eta 0.1), k2 = 5e6 N/m (eta 0.2); slope "
         "between 2 and 20 kHz",
         "1e-10 on T (exact); 1e-3 on the slope, which tends to -80 only asymptotically "
         "(about 2e-5 off here)", two_stage_uniaxial, published=True),
]
