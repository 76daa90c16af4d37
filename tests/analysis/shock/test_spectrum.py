"""The response-spectrum design check: modal combination by hand, and closed forms."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from vibiso.analysis.shock.spectrum import (
    DesignSpectrum,
    combine_modes,
    cqc_correlation,
    response_spectrum_check,
)
from vibiso.engine.modes import effective_mass, solve_modes
from vibiso.errors import AnalysisError, ModelError
from vibiso.model.builders import single_stage
from vibiso.model.points import Point
from vibiso.model.system import RigidBody

# --- modal combination, by hand on three modes --------------------------------------

R = np.array([3.0, -4.0, 12.0])  # modal peaks of one quantity, signed
F3 = np.array([10.0, 20.0, 40.0])
ZETA = 0.05


def _rho_equal_damping(r: float, z: float) -> float:
    """Der Kiureghian's correlation for equal damping: 8 z^2 (1 + r) r^1.5 /
    ((1 - r^2)^2 + 4 z^2 r (1 + r)^2)."""
    return 8 * z**2 * (1 + r) * r**1.5 / ((1 - r**2) ** 2 + 4 * z**2 * r * (1 + r) ** 2)


def test_srss_nrl_and_abs_by_hand():
    assert combine_modes(R, combination="srss") == pytest.approx(13.0)  # sqrt(9 + 16 + 144)
    assert combine_modes(R, combination="nrl") == pytest.approx(12.0 + 5.0)  # 12 + sqrt(9 + 16)
    assert combine_modes(R, combination="abs") == pytest.approx(19.0)
    # the NRL sum takes the largest mode of each quantity on its own
    two = np.array([[3.0, 1.0], [-4.0, 0.0], [12.0, -2.0]])
    np.testing.assert_allclose(combine_modes(two, combination="nrl"), [17.0, 2.0 + 1.0])


def test_cqc_by_hand_on_three_modes():
    # r = 2, 4 and 2: rho12 = 8 (0.05^2) 3 2^1.5 / (9 + 4 (0.05^2) 2 9) = 0.16971 / 9.18
    rho12 = _rho_equal_damping(2.0, ZETA)
    assert rho12 == pytest.approx(0.0184865, rel=1e-5)
    rho13, rho23 = _rho_equal_damping(4.0, ZETA), _rho_equal_damping(2.0, ZETA)
    total = (R**2).sum() + 2 * (rho12 * R[0] * R[1] + rho13 * R[0] * R[2]
                                + rho23 * R[1] * R[2])
    assert combine_modes(R, F3, combination="cqc", damping_ratio=ZETA) == pytest.approx(
        math.sqrt(total), rel=1e-12)
    rho = cqc_correlation(F3, ZETA)
    np.testing.assert_allclose(np.diag(rho), 1.0)
    np.testing.assert_allclose(rho, rho.T)
    assert rho[0, 2] == pytest.approx(rho13)


def test_cqc_unequal_damping_is_symmetric_and_reduces_to_equal():
    z = np.array([0.02, 0.05, 0.10])
    rho = cqc_correlation(F3, z)
    np.testing.assert_allclose(rho, rho.T, rtol=1e-12)
    np.testing.assert_allclose(np.diag(rho), 1.0, rtol=1e-12)
    # by hand: 8 sqrt(zi zj) (zi + r zj) r^1.5 / ((1-r^2)^2 + 4 zi zj r (1+r^2) + 4 (zi^2+zj^2) r^2)
    zi, zj, r = 0.02, 0.05, 2.0
    hand = 8 * math.sqrt(zi * zj) * (zi + r * zj) * r**1.5 / (
        (1 - r**2) ** 2 + 4 * zi * zj * r * (1 + r**2) + 4 * (zi**2 + zj**2) * r**2)
    assert rho[0, 1] == pytest.approx(hand, rel=1e-12)
    assert cqc_correlation(F3, [ZETA] * 3)[0, 1] == pytest.approx(_rho_equal_damping(2.0, ZETA))


def test_cqc_tends_to_srss_for_separated_modes_and_to_the_sum_for_coincident_ones():
    separated = np.array([1.0, 30.0, 900.0])
    cqc = combine_modes(R, separated, combination="cqc", damping_ratio=ZETA)
    assert cqc == pytest.approx(13.0, rel=1e-3)
    same = np.full(3, 25.0)
    positive = np.abs(R)
    assert combine_modes(positive, same, combination="cqc", damping_ratio=ZETA) == \
        pytest.approx(19.0, rel=1e-12)  # rho = 1: the absolute sum, modes in phase
    # ... and in general the modulus of the signed sum, |3 - 4 + 12|
    assert combine_modes(R, same, combination="cqc", damping_ratio=ZETA) == pytest.approx(11.0)


def test_combination_errors():
    with pytest.raises(AnalysisError, match=r"combination 'srs' \(did you mean \"srss\"\?\)"):
        combine_modes(R, combination="srs")
    with pytest.raises(AnalysisError, match=r"CQC combination needs the modes' frequencies_hz"):
        combine_modes(R, combination="cqc")
    with pytest.raises(AnalysisError, match=r"damping_ratio: expected one ratio > 0"):
        combine_modes(R, F3, combination="cqc", damping_ratio=[0.05, 0.05])


# --- the design spectrum ------------------------------------------------------------

def test_design_spectrum_interpolates_in_log_log_and_converts_by_pseudo_relations():
    table = DesignSpectrum("z", [10.0, 100.0], [1.0, 100.0], kind="acceleration")
    f = math.sqrt(10.0 * 100.0)  # halfway in log: 10 m/s^2 (slope 2)
    w = 2 * math.pi * f
    assert table.displacement([f])[0] == pytest.approx(10.0 / w**2, rel=1e-12)
    velocity = DesignSpectrum("z", [10.0, 100.0], [1.0, 100.0], kind="velocity")
    assert velocity.displacement([f])[0] == pytest.approx(10.0 / w, rel=1e-12)
    disp = DesignSpectrum("z", [10.0, 100.0], [1.0, 100.0], kind="displacement")
    assert disp.displacement([10.0])[0] == pytest.approx(1.0)
    with pytest.raises(AnalysisError, match=r"'z': 200 Hz outside its 10 to 100 Hz; .*clamp"):
        table.displacement([50.0, 200.0])
    clamped = DesignSpectrum("z", [10.0, 100.0], [1.0, 100.0], outside="clamp")
    assert clamped.displacement([200.0])[0] == pytest.approx(100.0 / (2 * math.pi * 200) ** 2)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"direction": "w"}, r"design spectrum 'w'\.direction: 'w' is not one of x, y, z"),
    ({"kind": "acceleraton"},
     r"kind: 'acceleraton' is not one of .* \(did you mean \"acceleration\"\?\)"),
    ({"frequencies_hz": [10.0]}, r"frequencies_hz: expected at least 2"),
    ({"frequencies_hz": [10.0, 5.0]}, r"increase strictly"),
    ({"values": [1.0, -1.0]}, r"values must be > 0 \(the table is interpolated in log-log\)"),
    ({"values": [1.0, 2.0, 3.0]}, r"3 values for 2 frequencies"),
])
def test_design_spectrum_refuses_bad_tables(kwargs, match):
    args = {"direction": "z", "frequencies_hz": [10.0, 100.0], "values": [1.0, 2.0], **kwargs}
    with pytest.raises(ModelError, match=match):
        DesignSpectrum(**args)


# --- the whole check on uncoupled models ----------------------------------------------

MASS, K = 500.0, np.array([2e6, 3e6, 4e6, 1e5, 1e5, 1e5])
ACC = 30 * 9.81  # a flat design acceleration, m/s^2


def _uncoupled(arms=((0.0, 0.0, 0.0),)) -> object:
    """A block on isolators in the plane of its CoG, local axes the global ones: each
    translation is a mode of its own (fn = sqrt(n k / m) / 2 pi)."""
    body = RigidBody(name="box", mass=MASS, inertia=[40.0, 50.0, 60.0], cog=[0.0, 0.0, 0.5])
    return single_stage(body, np.array(arms, dtype=float), K, axes=np.eye(3))


def _flat(direction: str) -> DesignSpectrum:
    return DesignSpectrum(direction, [0.1, 1e4], [ACC, ACC])


def test_single_mount_peak_deflection_is_the_spectral_displacement():
    system = _uncoupled()
    check = response_spectrum_check(system, [_flat("x"), _flat("z")], combination="srss")
    for d, (axis, k) in enumerate(((0, K[0]), (2, K[2]))):
        wn = math.sqrt(k / MASS)
        spectral = ACC / wn**2  # D(fn), and the participation of the physical DOF is 1
        assert check.deflections[d, 0, axis] == pytest.approx(spectral, rel=1e-9)
        assert check.forces[d, 0, axis] == pytest.approx(k * spectral, rel=1e-9)
        assert check.body_accelerations[d, 0, axis] == pytest.approx(ACC, rel=1e-9)
        assert check.body_accelerations_g[d, 0, axis] == pytest.approx(30.0, rel=1e-9)
        others = np.delete(check.deflections[d, 0], axis)
        assert np.all(others < 1e-9 * spectral)
        mode = int(np.argmax(check.mass_fractions[d]))
        assert check.frequencies_hz[mode] == pytest.approx(wn / (2 * math.pi), rel=1e-9)
        assert check.participation[d, mode] ** 2 == pytest.approx(MASS, rel=1e-9)
    assert check.method == "response spectrum, srss" and check.directions == ("x", "z")


def test_four_mounts_share_the_shock_and_every_rule_agrees_on_one_mode():
    arms = [(0.4, 0.3, 0.0), (-0.4, 0.3, 0.0), (0.4, -0.3, 0.0), (-0.4, -0.3, 0.0)]
    system = _uncoupled(arms)
    wn = math.sqrt(4 * K[2] / MASS)
    for rule in ("nrl", "srss", "cqc", "abs"):
        check = response_spectrum_check(system, _flat("z"), combination=rule)
        np.testing.assert_allclose(check.deflections[0, :, 2], ACC / wn**2, rtol=1e-8)
        np.testing.assert_allclose(check.forces[0, :, 2], K[2] * ACC / wn**2, rtol=1e-8)


def test_participation_squared_is_the_effective_mass(rafted):
    """The signed participation the check uses squares to engine.modes.effective_mass."""
    spectrum = DesignSpectrum("y", [0.1, 1e3], [1.0, 1.0])
    check = response_spectrum_check(rafted, spectrum)
    masses = effective_mass(rafted, solve_modes(rafted)).masses[1]
    np.testing.assert_allclose(check.participation[0] ** 2, masses, rtol=1e-9,
                               atol=1e-9 * masses.max())
    assert check.mass_fractions[0].sum() == pytest.approx(1.0, rel=1e-9)


def test_sway_and_deflection_limits_are_flagged():
    spectral = ACC / (K[2] / MASS)
    base = _uncoupled()
    system = dataclasses.replace(base, isolators=(dataclasses.replace(
        base.isolators[0], max_shock_deflection=(1.0, 1.0, 0.5 * spectral)),))
    points = [Point("flange", "box", (0.3, 0.0, 1.0), sway_space=0.9 * spectral),
              Point("cable", "box", (0.0, 0.2, 0.0), sway_space=(1.0, 1.0, 1.1 * spectral))]
    check = response_spectrum_check(system, [_flat("x"), _flat("z")], points)
    np.testing.assert_allclose(check.sway[1, :, 2], spectral, rtol=1e-9)
    assert check.points == ("flange", "cable")
    (along_x,) = check.exceedances("x")  # the x mode is softer: D = A m / k_x
    assert (along_x.name, along_x.component) == ("flange", "|xyz|")
    assert along_x.peak == pytest.approx(ACC / (K[0] / MASS), rel=1e-9)
    deflection, sway = check.exceedances("z")
    assert (deflection.kind, deflection.name, deflection.component) == ("isolator", "I1", "r")
    assert deflection.peak == pytest.approx(spectral) and deflection.limit == 0.5 * spectral
    assert (sway.kind, sway.name, sway.component) == ("point", "flange", "|xyz|")
    assert sway.ratio == pytest.approx(1 / 0.9) and math.isnan(sway.time_s)
    assert len(check.flags) == 3
    assert check.flags[2].startswith("point flange |xyz| ") and check.flags[2].endswith(
        "(shock along z)")
    # the model's points are the default
    with_points = dataclasses.replace(system, points=tuple(points))
    assert response_spectrum_check(with_points, _flat("z")).points == ("flange", "cable")


def test_design_check_errors():
    system = _uncoupled()
    with pytest.raises(AnalysisError, match=r"point 'p': unknown body 'bx' \(did you mean "
                       r"\"box\"\?\)"):
        response_spectrum_check(system, _flat("z"), [Point("p", "bx", (0, 0, 0))])
    with pytest.raises(AnalysisError, match=r"points: expected Point values"):
        response_spectrum_check(system, _flat("z"), [("box", (0, 0, 0))])
    with pytest.raises(AnalysisError, match=r"direction z given twice"):
        response_spectrum_check(system, [_flat("z"), _flat("z")])
    narrow = DesignSpectrum("z", [1.0, 2.0], [1.0, 1.0])
    with pytest.raises(AnalysisError, match=r"Hz outside its 1 to 2 Hz"):
        response_spectrum_check(system, narrow)
    with pytest.raises(AnalysisError, match=r"expected a DesignSpectrum"):
        response_spectrum_check(system, [])
    with pytest.raises(AnalysisError, match=r"no design spectrum for direction 'y'"):
        response_spectrum_check(system, _flat("z")).exceedances("y")


def test_a_rigid_body_mode_taking_part_is_refused():
    """A body free along x: a shock along z is answered, one along x is not."""
    from vibiso.errors import RigidBodyModeWarning

    body = RigidBody(name="box", mass=MASS, inertia=[40.0, 50.0, 60.0], cog=[0.0, 0.0, 0.0])
    arms = [(0.4, 0.3, 0.0), (-0.4, 0.3, 0.0), (0.4, -0.3, 0.0), (-0.4, -0.3, 0.0)]
    free_x = single_stage(body, arms, [0.0, 3e6, 4e6, 0.0, 0.0, 0.0], axes=np.eye(3))
    with pytest.warns(RigidBodyModeWarning):
        check = response_spectrum_check(free_x, _flat("z"))
    wn = math.sqrt(4 * 4e6 / MASS)
    np.testing.assert_allclose(check.deflections[0, :, 2], ACC / wn**2, rtol=1e-8)
    with pytest.warns(RigidBodyModeWarning), pytest.raises(
            AnalysisError, match=r"rigid-body \(zero-frequency\) mode takes part in a shock "
            r"along x: some body is not supported"):
        response_spectrum_check(free_x, _flat("x"))


def test_damping_ratio_is_checked():
    with pytest.raises(AnalysisError, match=r"damping_ratio: expected one ratio > 0, or one "
                       r"per mode \(6\), got -0\.1"):
        response_spectrum_check(_uncoupled(), _flat("z"), combination="cqc", damping_ratio=-0.1)


def test_single_mode_check_with_the_pulse_srs_is_the_transient_peak():
    """Three implementations agree on a one-mode shock: the design check fed the SRS of a
    pulse (relative displacement, as a displacement spectrum) gives the peak deflection
    that the transient analysis (vibiso.analysis.shock.transient, its own integrator)
    finds.  (Its acceleration is the pseudo-acceleration w^2 D, which with damping is not
    the peak absolute acceleration.)"""
    from vibiso.analysis.shock.srs import shock_response_spectrum
    from vibiso.analysis.shock.transient import shock_response
    from vibiso.model.pulses import Pulse

    zeta = 0.05
    c = 2 * zeta * np.sqrt(K * MASS)
    body = RigidBody(name="box", mass=MASS, inertia=[40.0, 50.0, 60.0], cog=[0.0, 0.0, 0.5])
    system = single_stage(body, [(0.0, 0.0, 0.0)], K, axes=np.eye(3), damping=c)
    pulse = Pulse("half-sine", 15.0, 0.011)
    fn = math.sqrt(K[2] / MASS) / (2 * math.pi)
    table = fn * np.array([0.999, 1.0, 1.001])
    srs = shock_response_spectrum(pulse, table, q=1 / (2 * zeta))
    spectrum = DesignSpectrum("z", table, srs.relative_displacement, kind="displacement")
    check = response_spectrum_check(system, spectrum, damping_ratio=zeta)
    transient = shock_response(system, pulse, "z")
    peak = abs(transient.peak("isolator deflection", "I1.r").value)
    assert check.deflections[0, 0, 2] == pytest.approx(peak, rel=1e-3)
    assert check.deflections[0, 0, 2] == pytest.approx(srs.relative_displacement[1], rel=1e-12)
