"""Transient shock response: closed forms, energy, the two integrators, limits, bad input."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad, solve_ivp

import vibiso
from tests.strategies import systems
from vibiso import AnalysisError, ModelError
from vibiso.analysis.shock import run_shock_cases, shock_response
from vibiso.model.points import Point
from vibiso.model.pulses import Pulse
from vibiso.model.shock import ShockCase
from vibiso.model.units import GRAVITY

MASS, K = 100.0, 4e5          # fn = 10.07 Hz


def _sdof(**isolator) -> vibiso.System:
    body = vibiso.RigidBody("m", MASS, [10.0, 12.0, 14.0], [0, 0, 0])
    mount = vibiso.Isolator("I", "m", [0, 0, 0], [K, 2 * K, 3 * K, 5e4, 6e4, 7e4], **isolator)
    return vibiso.System(bodies=(body,), isolators=(mount,))


def half_sine_peaks(fn_t: float) -> float:
    """max |z| omega^2 / A for an undamped SDOF under the base pulse A sin(pi t / T).

    z'' + w^2 z = -A sin(W t), W = pi / T:  z = -A / (w^2 - W^2) (sin W t - (W / w) sin w t)
    while the pulse lasts; its extrema there are where cos W t = cos w t, t = 2 pi n / (w +- W).
    After it, free vibration of amplitude sqrt(z(T)^2 + (z'(T) / w)^2).
    """
    w, T = 2 * np.pi, fn_t            # fn = 1 Hz, T = fn_t s
    W = np.pi / T

    def z(t):
        return -(np.sin(W * t) - W / w * np.sin(w * t)) / (w**2 - W**2)

    def zdot(t):
        return -(W * np.cos(W * t) - W * np.cos(w * t)) / (w**2 - W**2)

    candidates = [T]
    for rate in (w + W, abs(w - W)):
        n = np.arange(1, int(rate * T / (2 * np.pi)) + 2)
        candidates += [t for t in 2 * np.pi * n / rate if t <= T]
    primary = max(abs(z(t)) for t in candidates)
    residual = np.hypot(z(T), zdot(T) / w)
    return max(primary, residual) * w**2


@pytest.mark.parametrize("fn_t", np.geomspace(0.1, 10, 9))
def test_half_sine_matches_the_analytic_shock_spectrum(fn_t):
    """Peak absolute acceleration and relative displacement of an undamped mount, both
    regimes (primary: fn T > ~0.6, residual: below), to 1e-4."""
    system = _sdof()
    fn = np.sqrt(K / MASS) / (2 * np.pi)
    T = fn_t / fn
    peak_g = 15.0
    period = 1 / fn
    result = shock_response(system, Pulse("half-sine", peak_g, T), "z",
                            end_s=T + 1.2 * period,
                            time_step_s=min(T, period) / 4000)
    assert result.method == "modal"
    expected = half_sine_peaks(fn_t) * peak_g * GRAVITY      # max |abs acc|
    acc = result.peak("absolute acceleration", "m.z")
    disp = result.peak("relative displacement", "m.z")
    assert abs(acc.value) == pytest.approx(expected, rel=1e-4)
    assert abs(disp.value) == pytest.approx(expected / (2 * np.pi * fn) ** 2, rel=1e-4)
    # the foundation's own travel: u = A T / pi (t - T / pi sin(pi t / T)) during the pulse,
    # then at the velocity 2 A T / pi
    A, t = peak_g * GRAVITY, result.times_s
    during = A * T / np.pi * (t - T / np.pi * np.sin(np.pi * np.minimum(t, T) / T))
    travel = np.where(t <= T, during, A * T**2 / np.pi + 2 * A * T / np.pi * (t - T))
    assert _relative(result.foundation_displacement[:, 2], travel) < 1e-6


def _energy(system, result):
    M, Kmat = vibiso.assemble(system).mass, vibiso.assemble(system).stiffness
    z, v = result.relative_displacement, result.relative_velocity
    return 0.5 * np.einsum("ni,ij,nj->n", v, M, v) + 0.5 * np.einsum("ni,ij,nj->n", z, Kmat, z)


@pytest.mark.parametrize("method", ["modal", "direct"])
def test_undamped_model_conserves_energy_after_the_pulse(method):
    system = vibiso.load("examples/paper_rafted.toml")
    pulse = Pulse("half-sine", 15, 0.011)
    result = shock_response(system, pulse, [0.3, 0.2, 1.0], end_s=1.0,
                            time_step_s=2e-4, method=method)
    energy = _energy(system, result)[result.times_s > pulse.end_s + 1e-9]
    assert energy[0] > 0
    assert np.abs(energy / energy[0] - 1).max() < 1e-9


def _classical(system, eta):
    """The same model with one loss factor on every isolator and no viscous damping."""
    return dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(iso, loss_factor=eta, damping=np.zeros(6))
        for iso in system.isolators))


def _relative(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@settings(max_examples=12, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(system=systems(max_bodies=1, max_two_stage=0, max_links=0),
       eta=st.sampled_from([0.0, 0.05, 0.2]), direction=st.sampled_from(["x", "y", "z"]))
def test_modal_and_direct_agree_on_random_six_dof_models(system, eta, direction):
    _agree(_classical(system, eta), direction)


@settings(max_examples=8, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(system=systems(max_bodies=2, max_two_stage=2, coincident_points=True),
       eta=st.sampled_from([0.0, 0.1]))
def test_modal_and_direct_agree_on_random_two_stage_models(system, eta):
    # coincident points: a rigid 6-DOF motion deflects no isolator, so it may rotate
    _agree(_classical(system, eta), [1.0, -0.5, 0.7, 0.2, -0.1, 0.3])


def _agree(system, direction):
    pulse = Pulse("haversine", 10, 0.02)
    fmax = vibiso.solve_modes(system).frequencies_hz.max()
    common = {"end_s": 0.3, "time_step_s": min(1 / (20 * fmax), 1e-3)}
    modal = shock_response(system, pulse, direction, method="modal", **common)
    direct = shock_response(system, pulse, direction, method="direct", **common)
    assert (modal.method, direct.method) == ("modal", "direct")
    for name in ("relative_displacement", "relative_velocity", "absolute_acceleration",
                 "deflections", "forces"):
        assert _relative(getattr(modal, name), getattr(direct, name)) < 1e-6, name


def test_direct_matches_an_ode_solver_with_non_classical_damping():
    """A viscous damper on one isolator of the rafted model: the direct recurrence against
    scipy's adaptive integrator on the same equations (absolute coordinates)."""
    system = vibiso.load("examples/paper_rafted.toml")
    first = system.isolators[0]
    system = dataclasses.replace(system, isolators=(
        dataclasses.replace(first, damping=np.diag(first.stiffness) * 2e-3),
        *system.isolators[1:]))
    pulse = Pulse("sawtooth", 8, 0.015)
    result = shock_response(system, pulse, "z", end_s=0.2, time_step_s=2e-5)
    assert result.method == "direct"
    M, Kmat, C = (vibiso.assemble(system).mass, vibiso.assemble(system).stiffness,
                  vibiso.assemble(system).damping)
    r = np.tile([0, 0, 1, 0, 0, 0], len(system.bodies)).astype(float)
    n = system.ndof

    def rhs(t, x):
        a = pulse.acceleration_at(t)
        return np.concatenate([x[n:], np.linalg.solve(M, -Kmat @ x[:n] - C @ x[n:] - M @ r * a)])

    # in two pieces, either side of the sawtooth's drop at T
    t = result.times_s[::500]
    options = {"rtol": 1e-10, "atol": 1e-14, "method": "DOP853", "max_step": 2e-4}
    first = solve_ivp(rhs, (0, pulse.duration_s), np.zeros(2 * n),
                      t_eval=t[t <= pulse.duration_s], **options)
    second = solve_ivp(rhs, (pulse.duration_s, 0.2), first.y[:, -1] if first.t[-1] ==
                       pulse.duration_s else solve_ivp(rhs, (0, pulse.duration_s),
                                                       np.zeros(2 * n), **options).y[:, -1],
                       t_eval=t[t > pulse.duration_s], **options)
    ode = np.concatenate([first.y[:n].T, second.y[:n].T])
    assert _relative(result.relative_displacement[::500], ode) < 1e-6


def test_rigid_motion_matches_the_base_motion_machinery():
    """At a frequency far below the modes the bodies follow the foundation: the
    acceleration transmissibility of base_motion is the rigid motion used here, and the
    foundation's travel is the double integral of the pulse (by quadrature)."""
    system = vibiso.load("examples/paper_rafted.toml")
    about = np.array([0.3, -0.2, 0.1])
    pulse = Pulse("half-sine", 1, 0.01)
    end = 0.02
    travel, _ = quad(lambda t: (end - t) * pulse.acceleration_at(t), 0, pulse.end_s,
                     epsabs=1e-14)
    # rotations too on a model whose mounts a rigid rotation does not strain (the rafted
    # example's offset mounts it does: see the test below)
    single = _sdof()
    for model, labels in ((system, ("x", "y", "z")), (single, ("x", "y", "z", "rx", "ry", "rz"))):
        trans = vibiso.acceleration_transmissibility(model, [1e-4], about=about)
        for label in labels:
            k = ("x", "y", "z", "rx", "ry", "rz").index(label)
            result = shock_response(model, pulse, np.eye(6)[k], about=about, end_s=end,
                                    time_step_s=1e-5)
            expected = [trans.motion(dof, f"ground.{label}", kind="acceleration")[0].real
                        for dof in model.dof_labels]
            np.testing.assert_allclose(result.foundation_displacement[-1] / travel, expected,
                                       rtol=1e-6, atol=1e-6)


def test_limits_are_flagged():
    fn_t = 1.0
    fn = np.sqrt(K / MASS) / (2 * np.pi)
    peak = half_sine_peaks(fn_t) * 15 * GRAVITY / (2 * np.pi * fn) ** 2   # relative z, m
    point = Point("flange", "m", [0.0, 0.0, 0.0], sway_space=[1.0, 1.0, 0.99 * peak])
    far = Point("far", "m", [0.0, 0.0, 0.0], sway_space=1.01 * peak)
    system = dataclasses.replace(_sdof(max_shock_deflection=0.98 * peak), points=(point, far))
    result = shock_response(system, Pulse("half-sine", 15, fn_t / fn), "z",
                            time_step_s=1 / fn / 4000)
    flagged = {(x.kind, x.name, x.component): x for x in result.exceedances}
    assert set(flagged) == {("isolator", "I", "|pqr|"), ("point", "flange", "z")}
    assert flagged["isolator", "I", "|pqr|"].ratio == pytest.approx(1 / 0.98, rel=1e-4)
    assert flagged["point", "flange", "z"].peak == pytest.approx(peak, rel=1e-4)
    np.testing.assert_allclose(result.point("flange")[:, 2], result.motion("m.z"), atol=1e-15)


def test_forces_follow_the_sign_convention():
    """A mount under a body pushed down by the shock (foundation up) is compressed: its
    deflection d = u_a - u_b is negative along p = z, and its force on the body +p."""
    system = _sdof()
    result = shock_response(system, Pulse("half-sine", 10, 0.005), "z", end_s=0.01)
    deflection, force = result.isolator("I")
    k = np.argmax(np.abs(deflection[:, 0]))
    assert deflection[k, 0] < 0 and force[k, 0] == pytest.approx(-K * deflection[k, 0])


def test_a_shock_case_runs_as_the_function():
    system = _sdof()
    case = ShockCase("drop", Pulse("half-sine", 15, 0.011), "-z", end_s=0.1)
    (run,) = run_shock_cases(system, cases=[case])
    assert run.relative_displacement == pytest.approx(shock_response(
        system, Pulse("half-sine", 15, 0.011), [0, 0, -1], end_s=0.1
    ).relative_displacement)


def test_a_record_on_its_own_grid_is_the_pulse_sampled():
    system = _sdof()
    pulse = Pulse("half-sine", 15, 0.011)
    record = pulse.sample(1e-4)
    a = shock_response(system, pulse, "z", end_s=0.2, time_step_s=1e-4)
    b = shock_response(system, record, "z", end_s=0.2)
    assert b.times_s[1] == pytest.approx(1e-4)
    np.testing.assert_allclose(b.relative_displacement, a.relative_displacement, atol=1e-15)


@pytest.mark.parametrize(("call", "error", "match"), [
    (lambda s, p: shock_response(s, p, "w"), ModelError, r"direction: unknown direction 'w'"),
    (lambda s, p: shock_response(s, p, "zz"), ModelError, r'did you mean "z"'),
    (lambda s, p: shock_response(s, p, [0, 0]), ModelError, "3 values or 6 values"),
    (lambda s, p: shock_response(s, p, "z", end_s=-1.0), ModelError,
     r"end_s: must be > 0, got -1"),
    (lambda s, p: shock_response(s, p, "z", time_step_s=0.0), ModelError,
     r"time_step_s: must be > 0"),
    (lambda s, p: shock_response(s, p, "z", method="exact"), AnalysisError, "unknown method"),
    (lambda s, p: shock_response(s, p, "z", end_s=1e3, time_step_s=1e-6),
     AnalysisError, "more than 2000000"),
    (lambda s, p: shock_response(s, p, "z", end_s=0.05).point("flang"), AnalysisError,
     r"unknown point 'flang' \(did you mean \"flange\"\?\)"),
    (lambda s, p: shock_response(s, "half-sine"), AnalysisError, "expected a Pulse or a Record"),
    (lambda s, p: ShockCase("c", p, "up"), ModelError,
     r"shock case 'c'.direction: unknown direction 'up'"),
])
def test_bad_input(call, error, match):
    system = dataclasses.replace(_sdof(), points=(Point("flange", "m", [0, 0, 0.1]),))
    with pytest.raises(error, match=match):
        call(system, Pulse("half-sine", 15, 0.011))


def test_modal_is_refused_for_non_classical_damping():
    system = _sdof(damping=[10.0, 0, 0, 0, 0, 0])
    system = dataclasses.replace(system, isolators=(
        *system.isolators, vibiso.Isolator("J", "m", [0.5, 0, 0], [K, K, K, 0, 0, 0],
                                           loss_factor=0.3)))
    with pytest.raises(AnalysisError, match=r'not classical.*method="direct"'):
        shock_response(system, Pulse("half-sine", 15, 0.011), "z", method="modal")


def test_rotation_strains_offset_mounts_as_the_absolute_equations_say():
    """Paper-formulation mounts with point_b below point_a are strained by a rigid rotation
    of everything: the relative formulation's extra loads against the absolute equations
    M q'' + K q = -sum G^T K_e G_g u_g (the base-motion load) solved by scipy, and both
    integrators."""
    from vibiso.engine import elements
    from vibiso.model.geometry import point_transfer

    body = vibiso.RigidBody("m", MASS, [10.0, 12.0, 14.0], [0, 0, 0.2])
    mounts = tuple(vibiso.Isolator(f"I{n}", "m", p, [K, K, 2 * K, 1e3, 1e3, 1e3],
                                   point_b=np.add(p, [0.05, 0, -0.1]))
                   for n, p in enumerate([[1, 0, 0], [-1, 1, 0], [-1, -1, 0]]))
    system = vibiso.System(bodies=(body,), isolators=mounts)
    pulse, about, e = Pulse("half-sine", 1, 0.02), np.array([0.0, 0.0, -0.5]), np.eye(6)[3]
    result = shock_response(system, pulse, "rx", about=about, end_s=0.3, time_step_s=1e-5)
    direct = shock_response(system, pulse, "rx", about=about, end_s=0.3, time_step_s=1e-5,
                            method="direct")
    assert _relative(result.deflections, direct.deflections) < 1e-6
    A, T = pulse.peak, pulse.duration_s

    def travel(t):
        return np.where(t <= T, A * T / np.pi * (t - T / np.pi * np.sin(np.pi * min(t, T) / T)),
                        A * T**2 / np.pi + 2 * A * T / np.pi * (t - T))

    pull = sum(elements.element_map(system, iso).local.T @ iso.stiffness @ elements.ground_map(iso)
               @ point_transfer(iso.point_b - about) @ e for iso in mounts)
    M, Kmat = vibiso.assemble(system).mass, vibiso.assemble(system).stiffness

    def rhs(t, x):
        return np.concatenate([x[6:], np.linalg.solve(M, -Kmat @ x[:6] - pull * travel(t))])

    t = result.times_s[::1000]
    ode = solve_ivp(rhs, (0, t[-1]), np.zeros(12), t_eval=t, rtol=1e-11, atol=1e-15,
                    method="DOP853", max_step=1e-3)
    rigid = point_transfer(body.cog - about) @ e
    relative = ode.y[:6].T - np.outer([travel(x) for x in t], rigid)
    assert _relative(result.relative_displacement[::1000], relative) < 1e-6
    assert np.abs(result.deflections).max() > 0


def test_unknown_body_and_bad_clearance():
    with pytest.raises(ModelError, match=r'points\[0\] "p".body: unknown body "mm"'):
        dataclasses.replace(_sdof(), points=(Point("p", "mm", [0, 0, 0]),))
    with pytest.raises(ModelError, match=r"max_shock_deflection: a clearance must be > 0"):
        _sdof(max_shock_deflection=-0.01)
    with pytest.raises(ModelError, match=r"sway_space: expected one clearance"):
        Point("p", "m", [0, 0, 0], sway_space=[1, 2])


def test_a_truncated_basis_with_the_static_correction_approaches_the_full_one():
    """The rafted example's 8 lowest modes (to 14 Hz of 29) and the static correction for
    the rest, under a slow pulse: within 0.1 % of all 12 modes."""
    system = vibiso.load("examples/paper_rafted.toml")
    pulse = Pulse("haversine", 2, 0.3)
    common = {"end_s": 0.6, "time_step_s": 5e-4}
    full = shock_response(system, pulse, [0.2, 0.1, 1.0], **common)
    part = shock_response(system, pulse, [0.2, 0.1, 1.0], modes=vibiso.solve_modes(system, n=8),
                          **common)
    assert part.method == "modal (8 of 12 modes, static correction)"
    for name in ("relative_displacement", "deflections", "forces", "absolute_acceleration"):
        assert _relative(getattr(part, name), getattr(full, name)) < 1e-3, name
    with pytest.raises(AnalysisError, match="expected the Modes of this system"):
        shock_response(_sdof(), pulse, "z", modes=vibiso.solve_modes(system, n=8))


def test_a_large_model_takes_its_lowest_modes_and_says_when_they_stop_short(monkeypatch):
    """The path of a model beyond the dense limit (the limit lowered to reach it with the
    rafted example): the modes below BASIS_FACTOR / T with the static correction through
    the sparse matrices, within 0.5 % of the full run (the next mode is near the pulse);
    a warning when the basis stops below."""
    from vibiso.analysis.shock import transient

    system = vibiso.load("examples/paper_rafted.toml")
    slow = Pulse("half-sine", 2, 0.5)                        # asks for modes to 10 Hz
    full = shock_response(system, slow, "z", end_s=1.0, time_step_s=1e-3)
    monkeypatch.setattr(transient, "DENSE_LIMIT", 6)
    part = shock_response(system, slow, "z", end_s=1.0, time_step_s=1e-3)
    kept = int(np.sum(vibiso.solve_modes(system).frequencies_hz <= 10.0))
    assert part.method == f"modal ({kept} of 12 modes, static correction)" and kept < 12
    assert _relative(part.relative_displacement, full.relative_displacement) < 5e-3
    with pytest.warns(vibiso.ShockBasisWarning, match="the 12 lowest modes"):
        shock_response(system, Pulse("half-sine", 15, 0.011), "z", end_s=0.05)
