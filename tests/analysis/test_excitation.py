"""Excitation anywhere: point loads, unbalance, engine orders, base motion and
random vibration, each against a closed form, an invariance or a second method."""

import contextlib
import io
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import vibiso
from tests.strategies import off_resonance_frequencies, systems
from vibiso.analysis.base_motion import (
    BaseMotion,
    acceleration_transmissibility,
    base_motion_response,
)
from vibiso.analysis.excitation import (
    EngineOrder,
    PointLoad,
    Unbalance,
    load_response,
    order_response,
    point_load_vector,
    unbalance_response,
)
from vibiso.analysis.random_vibration import random_response
from vibiso.analysis.response import load_resultant
from vibiso.errors import AnalysisError, ModelError
from vibiso.model.units import angular, hertz

MASS = 250.0
K_LOCAL = [2e6, 8e5, 1.2e6, 3e4, 4e4, 5e4]  # along p = z, q = x, r = y; about them
LOADS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")


def _oscillator(damping=(0.0,) * 6, loss_factor=0.0):
    """One body on one isolator at its CoG: every direction its own oscillator."""
    body = vibiso.RigidBody("m", MASS, [12.0, 15.0, 20.0], cog=[0.1, -0.2, 0.4])
    iso = vibiso.Isolator("k", "m", [0.1, -0.2, 0.4], K_LOCAL, damping=damping,
                          loss_factor=loss_factor)
    return vibiso.System((body,), (iso,))


# --- point loads ------------------------------------------------------------

def test_force_at_a_point_equals_force_and_moment_at_the_cog(rafted):
    machine = rafted.body("machine")
    point = machine.cog + np.array([0.4, -0.25, 0.6])
    direction = np.array([0.3, -1.0, 2.0])
    unit = direction / np.linalg.norm(direction)
    freq = np.geomspace(0.5, 80, 40)
    got = load_response(rafted, freq, PointLoad("machine", point, direction, amplitude=2 - 1j))
    h = vibiso.frf(rafted, freq, [f"machine.{name}" for name in LOADS], list(rafted.dof_labels))
    equivalent = (2 - 1j) * np.concatenate([unit, np.cross(point - machine.cog, unit)])
    expected = h.values @ equivalent
    np.testing.assert_allclose(got.displacements[..., 0], expected, rtol=1e-10,
                               atol=1e-12 * np.abs(expected).max())


def test_a_force_slides_along_its_line_and_a_moment_anywhere(two_stage):
    freq = np.geomspace(1, 50, 12)
    p, d = np.array([0.2, 0.1, 0.3]), np.array([1.0, 1.0, 0.0])
    a = load_response(two_stage, freq, PointLoad("machine", p, d))
    b = load_response(two_stage, freq, PointLoad("machine", p - 3.5 * d, d))
    np.testing.assert_allclose(a.displacements, b.displacements, rtol=1e-10, atol=1e-18)
    m1 = load_response(two_stage, freq, PointLoad("machine", p, d, kind="moment"))
    m2 = load_response(two_stage, freq, PointLoad("machine", -p, d, kind="moment"))
    np.testing.assert_array_equal(m1.displacements, m2.displacements)


def test_transmitted_forces_match_the_response_module(rafted):
    freq = np.geomspace(1, 60, 20)
    cog = rafted.body("machine").cog
    ours = load_response(rafted, freq, PointLoad("machine", cog, [0, 0, 1])).transmitted_forces()
    theirs = vibiso.transmitted_forces(rafted, freq, "machine.Fz")
    assert ours.isolators == theirs.isolators
    np.testing.assert_allclose(ours.values, theirs.values, rtol=1e-12,
                               atol=1e-12 * np.abs(theirs.values).max())


def test_a_load_case_is_the_sum_of_its_loads(two_stage):
    freq = np.geomspace(1, 50, 10)
    f = PointLoad("machine", [0.3, 0, 0.2], [0, 0, 1], amplitude=100.0)
    m = PointLoad("machine", [0, 0, 0], [1, 0, 0], kind="moment", amplitude=20j)
    both = load_response(two_stage, freq, {"case": [f, m], "f": f, "m": m})
    np.testing.assert_allclose(point_load_vector(two_stage, [f, m]),
                               f.vector(two_stage) + m.vector(two_stage))
    np.testing.assert_allclose(both.transmitted[..., 0], both.transmitted[..., 1]
                               + both.transmitted[..., 2], rtol=1e-12, atol=1e-9)
    assert both.inputs == ("case", "f", "m")


# --- unbalance --------------------------------------------------------------

def test_unbalance_transmitted_force_against_single_dof_closed_form():
    """Spin axis x: the force turns in y-z, u = y then v = z a quarter turn later."""
    system, me = _oscillator(), 0.02
    kz, ky = K_LOCAL[0], K_LOCAL[2]
    fn = hertz(np.sqrt(kz / MASS))
    rpm = 60 * fn * np.geomspace(0.01, 100, 41)
    result = unbalance_response(system, rpm,
                                Unbalance("m", system.body("m").cog, [1, 0, 0], me))
    w = angular(rpm / 60)
    forces = result.transmitted_forces()
    fz_expected = -1j * me * w**2 * kz / (kz - MASS * w**2)
    fy_expected = me * w**2 * ky / (ky - MASS * w**2)
    np.testing.assert_allclose(forces.component("Fz")[:, 0], fz_expected, rtol=1e-10)
    np.testing.assert_allclose(forces.component("Fy")[:, 0], fy_expected, rtol=1e-10)
    np.testing.assert_allclose(forces.component("Fx")[:, 0], 0, atol=1e-9)
    fz = np.abs(forces.component("Fz")[:, 0])
    # grows as w^2 well below resonance, tends to m e k / M well above
    assert fz[0] / (me * w[0] ** 2) == pytest.approx(1.0, rel=2e-4)
    assert fz[-1] == pytest.approx(me * kz / MASS, rel=2e-4)
    np.testing.assert_array_equal(result.speeds_rpm, rpm)
    np.testing.assert_allclose(result.frequencies_hz, rpm / 60)


def test_unbalance_phase_turns_the_force():
    system = _oscillator()
    rpm = [300.0, 900.0]
    base = unbalance_response(system, rpm, Unbalance("m", [0.1, -0.2, 0.4], [0, 0, 2], 0.01))
    turned = unbalance_response(system, rpm, Unbalance("m", [0.1, -0.2, 0.4], [0, 0, 1], 0.01,
                                                       phase_deg=90))
    np.testing.assert_allclose(turned.displacements, 1j * base.displacements, rtol=1e-12)
    u, v = Unbalance("m", [0, 0, 0], [0, 0, 1], 0.01).plane
    np.testing.assert_allclose(np.cross(u, v), [0, 0, 1])


# --- engine orders ----------------------------------------------------------

def test_engine_order_against_single_dof_closed_form():
    system = _oscillator()
    kz = K_LOCAL[0]
    rpm = np.linspace(200, 3000, 15)
    order = EngineOrder(2, "m", force=[0, 0, 150.0], phase_deg=30)
    result = order_response(system, rpm, order).response("order 2")
    w = angular(2 * rpm / 60)
    expected = 150 * np.exp(1j * np.pi / 6) / (kz - MASS * w**2)
    np.testing.assert_allclose(result.motion("m.z"), expected, rtol=1e-10)
    np.testing.assert_allclose(result.frequencies_hz, 2 * rpm / 60)


def test_engine_order_table_interpolates_linearly_in_rpm():
    system = _oscillator()
    table = EngineOrder(1.5, "m", force=[[0, 0, 100], [0, 0, 300]],
                        moment=[[10, 0, 0], [30, 0, 0]], speeds_rpm=[1000, 2000])
    constant = EngineOrder(1.5, "m", force=[0, 0, 200], moment=[20, 0, 0])
    a = order_response(system, [1500], table).responses[0]
    b = order_response(system, [1500], constant).responses[0]
    np.testing.assert_allclose(a.displacements, b.displacements, rtol=1e-12)
    np.testing.assert_allclose(table.amplitudes([1000, 1250, 2000])[:, 2], [100, 150, 300])
    with pytest.raises(AnalysisError, match=r"order 1.5: speed 2500 rpm is outside its "
                                            r"table, 1000 to 2000 rpm"):
        order_response(system, [1500, 2500], table)


def test_engine_orders_combine_in_power_across_orders_and_as_phasors_within_one():
    system = _oscillator()
    rpm = np.array([600.0, 1800.0])
    first = EngineOrder(1, "m", force=[0, 0, 50])
    second = EngineOrder(2, "m", force=[0, 0, 80], point=[0.5, 0, 0])
    result = order_response(system, rpm, [first, second])
    x1, x2 = (r.motion("m.z") for r in result.responses)
    np.testing.assert_allclose(result.rms_motion("m.z"), np.sqrt((abs(x1)**2 + abs(x2)**2) / 2))
    cancel = order_response(system, rpm, [first, EngineOrder(1, "m", force=[0, 0, 50],
                                                             phase_deg=180, name="opposed")])
    np.testing.assert_allclose(cancel.rms_transmitted(), 0, atol=1e-9)


# --- base motion ------------------------------------------------------------

def test_vertical_acceleration_transmissibility_with_viscous_damping():
    c = 3000.0
    system = _oscillator(damping=[c, 0, 0, 0, 0, 0])
    k = K_LOCAL[0]
    freq = np.geomspace(0.5, 200, 60)
    w = angular(freq)
    expected = (k + 1j * w * c) / (k - w**2 * MASS + 1j * w * c)
    t = acceleration_transmissibility(system, freq)
    np.testing.assert_allclose(t.motion("m.z", "ground.z", kind="acceleration"), expected,
                               rtol=1e-10)
    # the isolator's force is the body's inertia force: M a = -F on the body
    np.testing.assert_allclose(t.transmitted_forces("ground.z").component("Fz")[:, 0],
                               -MASS * expected, rtol=1e-10)


def test_ground_motion_per_point_equals_the_uniform_motion(single_stage):
    freq = np.geomspace(1, 40, 15)
    motion = BaseMotion(acceleration=[0.2, 0, 1.0, 0.05j, 0, 0], about=[1.0, 0.5, 0])
    per_point = BaseMotion(points={name: acc for name, acc in zip(
        [iso.name for iso in single_stage.isolators], motion.at_isolators(single_stage))})
    a = base_motion_response(single_stage, freq, motion)
    b = base_motion_response(single_stage, freq, per_point)
    np.testing.assert_allclose(a.displacements, b.displacements, rtol=1e-12)


def test_slow_ground_motion_carries_the_bodies_rigidly(rafted, single_stage):
    """Well below the modes the bodies follow the foundation: translations for the
    rafted system (its offset struts resist a rigid rotation), rotations too for
    single-stage mounts."""
    freq = [1e-3]
    t = acceleration_transmissibility(rafted, freq)
    for n, label in enumerate(("ground.x", "ground.y", "ground.z")):
        for body in ("machine", "raft"):
            acc = [t.motion(f"{body}.{d}", label, kind="acceleration")[0] for d in
                   ("x", "y", "z", "rx", "ry", "rz")]
            np.testing.assert_allclose(acc, np.eye(6)[n], atol=1e-6)
    about = np.array([2.0, -1.0, 0.5])
    t = acceleration_transmissibility(single_stage, freq, about=about)
    body = single_stage.bodies[0]
    rigid = vibiso.model.geometry.point_transfer(body.cog - about)
    got = np.array([[t.motion(f"{body.name}.{d}", label, kind="acceleration")[0]
                     for label in t.inputs] for d in ("x", "y", "z", "rx", "ry", "rz")])
    np.testing.assert_allclose(got, rigid, atol=1e-6)


def test_slow_ground_rotation_leaves_offset_bushings_unstrained():
    """A bushing's ground side follows the formulation: its point_b motion is
    carried to the elastic centre, so a rigid rotation strains nothing."""
    body = vibiso.RigidBody("m", 400.0, [30.0, 40.0, 50.0], cog=[0.0, 0.0, 0.6])
    isolators = [vibiso.Isolator(f"B{n}", "m", [x, y, 0.3], K_LOCAL, point_b=[x, y, 0.0],
                                 formulation="bushing", loss_factor=0.05)
                 for n, (x, y) in enumerate([(0.5, 0.4), (0.5, -0.4), (-0.5, 0.4), (-0.5, -0.4)])]
    system = vibiso.System((body,), isolators)
    about = np.array([0.3, -0.2, 0.1])
    t = acceleration_transmissibility(system, [1e-3], about=about)
    got = t.displacements[0] * -angular(1e-3) ** 2
    expected = vibiso.model.geometry.point_transfer(body.cog - about)
    np.testing.assert_allclose(got, expected, atol=1e-6)
    assert np.abs(t.deflections[0]).max() < 1e-6 * np.abs(t.displacements[0]).max()


@settings(max_examples=8, deadline=None)
@given(systems(), st.data())
def test_ground_translation_equals_the_relative_motion_formulation(system, data):
    """A second method: a rigid translation ``r`` of ground and bodies together strains
    no isolator, so the motion relative to it, ``z = q - r``, obeys ``Z z = w^2 M r``
    and the absolute acceleration is ``r_a + w^2 H M r_a`` per unit base acceleration."""
    freq = data.draw(off_resonance_frequencies(system, count=2))
    w = angular(freq)
    h = vibiso.frf(system, freq, [f"{b.name}.{load}" for b in system.bodies for load in LOADS],
                   list(system.dof_labels)).values
    t = acceleration_transmissibility(system, freq)
    mass = vibiso.assemble(system).mass
    for j, label in enumerate(("ground.x", "ground.y", "ground.z")):
        rigid = np.tile(np.eye(6)[j], len(system.bodies))
        expected = rigid + w[:, None] ** 2 * (h @ (mass @ rigid))
        got = -w[:, None] ** 2 * t.displacements[:, :, t.inputs.index(label)]
        np.testing.assert_allclose(got, expected, rtol=1e-6, atol=1e-6 * np.abs(expected).max())


@settings(max_examples=25, deadline=None)
@given(st.data())
def test_a_point_force_has_no_moment_about_its_own_point(rafted, data):
    system = rafted
    body = system.bodies[data.draw(st.integers(0, len(system.bodies) - 1))]
    coords = st.floats(-3.0, 3.0)
    point = np.array(data.draw(st.tuples(coords, coords, coords)))
    direction = np.array(data.draw(st.tuples(coords, coords, coords).filter(
        lambda v: np.linalg.norm(v) > 0.1)))
    force = PointLoad(body.name, point, direction, amplitude=3 + 4j)
    unit = direction / np.linalg.norm(direction)
    np.testing.assert_allclose(load_resultant(system, force.vector(system), about=point),
                               np.concatenate([(3 + 4j) * unit, np.zeros(3)]), atol=1e-12)
    moment = PointLoad(body.name, point, direction, kind="moment")
    np.testing.assert_allclose(load_resultant(system, moment.vector(system), about=-point),
                               np.concatenate([np.zeros(3), unit]), atol=1e-12)


# --- random vibration -------------------------------------------------------

def test_white_noise_base_acceleration_matches_miles():
    """Miles: a_rms = sqrt(pi/2 f_n Q S); the relative displacement is a_rms / w_n^2."""
    k, zeta, s = K_LOCAL[0], 0.02, 0.01
    c = 2 * zeta * np.sqrt(k * MASS)
    system = _oscillator(damping=[c, 0, 0, 0, 0, 0])
    fn, q = hertz(np.sqrt(k / MASS)), 1 / (2 * zeta)
    freq = np.geomspace(fn / 200, fn * 200, 20001)
    result = random_response(system, freq, s, BaseMotion(acceleration=[0, 0, 1, 0, 0, 0]))
    miles = np.sqrt(np.pi / 2 * fn * q * s)
    a_rms = result.motion_rms("m.z", "acceleration")
    assert a_rms == pytest.approx(miles, rel=0.01)
    # exactly, for viscous damping: a_rms^2 = pi/2 f_n (Q + 1/Q) S and
    # z_rms^2 = pi f_n Q S / (2 w_n^4)
    assert a_rms == pytest.approx(np.sqrt(np.pi / 2 * fn * (q + 1 / q) * s), rel=1e-3)
    assert result.deflection_rms("k")[0] == pytest.approx(miles / angular(fn) ** 2,
                                                          rel=1e-3)
    assert result.transmitted_rms()[0, 2] == pytest.approx(MASS * a_rms, rel=1e-3)


def test_white_noise_force_gives_the_closed_form_displacement():
    """Under a white force PSD S: x_rms^2 = S / (4 k c) for a viscous oscillator."""
    k, c, s = K_LOCAL[0], 2500.0, 4.0
    system = _oscillator(damping=[c, 0, 0, 0, 0, 0])
    fn = hertz(np.sqrt(k / MASS))
    freq = np.geomspace(fn / 300, fn * 100, 20001)
    load = PointLoad("m", system.body("m").cog, [0, 0, 1])
    result = random_response(system, freq, s, load)
    assert result.motion_rms("m.z") == pytest.approx(np.sqrt(s / (4 * k * c)), rel=1e-3)
    np.testing.assert_allclose(result.deflection_psd[:, 0, 0], result.displacement_psd[:, 2])


# --- bad input --------------------------------------------------------------

@pytest.mark.parametrize("make, message", [
    (lambda: PointLoad("m", [0, 0, 0], [0, 0, 0]),
     r'point load on "m"\.direction: must not be the zero vector'),
    (lambda: PointLoad("m", [0, 0], [0, 0, 1]), r"point: expected 3 values, got 2 values"),
    (lambda: PointLoad("m", [0, 0, 0], [0, 0, 1], kind="torque"),
     r'kind: expected "force" or "moment", got \'torque\''),
    (lambda: PointLoad("m", [0, 0, 0], [0, 0, 1], amplitude="1"),
     r"amplitude: expected numbers, got '1'"),
    (lambda: Unbalance("m", [0, 0, 0], [1, 0, 0], -0.1),
     r'unbalance on "m"\.mass_eccentricity: must be > 0'),
    (lambda: EngineOrder(0, "m", force=[0, 0, 1]), r"order: must be > 0"),
    (lambda: EngineOrder(1, "m", force=[[0, 0, 1]] * 3, speeds_rpm=[100, 200]),
     r'engine order "1"\.force: expected 3 values or 2x3 \(one row per table speed\)'),
    (lambda: EngineOrder(1, "m", force=[[0, 0, 1]] * 2, speeds_rpm=[200, 100]),
     r"speeds_rpm: expected at least two strictly increasing speeds"),
    (lambda: EngineOrder(1, "m", force=[0, 0, 1], speeds_rpm=[100, 200]),
     r"speeds_rpm goes with a force or moment table"),
    (lambda: BaseMotion(), r"base motion\.acceleration: give exactly one of acceleration"),
    (lambda: BaseMotion(acceleration=[0, 0, 1]), r"expected 6 values"),
    (lambda: BaseMotion(points={"k": [1, 2]}), r"points\.k: expected 3 or 6 values"),
])
def test_bad_excitation_is_a_model_error(make, message):
    with pytest.raises(ModelError, match=message):
        make()


@pytest.mark.parametrize("run, message", [
    (lambda s: load_response(s, [1.0], PointLoad("mm", [0, 0, 0], [0, 0, 1])),
     r'unknown body "mm" \(did you mean "m"\?\); bodies are: m'),
    (lambda s: load_response(s, [1.0], np.ones(5)), r"must be \(6,\) or \(6, nloads\)"),
    (lambda s: base_motion_response(s, [0.0, 1.0], BaseMotion(acceleration=[0, 0, 1, 0, 0, 0])),
     r"frequencies_hz must be finite and > 0"),
    (lambda s: base_motion_response(s, [1.0], BaseMotion(points={"kk": [0, 0, 1]})),
     r'"kk" is not a grounded isolator \(did you mean "k"\?\)'),
    (lambda s: unbalance_response(s, [0, 100], Unbalance("m", [0, 0, 0], [1, 0, 0], 0.1)),
     r"speeds_rpm must be finite and > 0"),
    (lambda s: random_response(s, [1.0, 2.0, 3.0], [1.0, 1.0], np.eye(6)[2]),
     r"one number or one per frequency \(3\), got shape \(2,\)"),
    (lambda s: random_response(s, [1.0, 3.0, 2.0], 1.0, np.eye(6)[2]),
     r"strictly increasing"),
    (lambda s: load_response(s, [1.0], np.eye(6)[2]).motion("m.z", kind="jerk"),
     r'unknown kind "jerk"'),
    (lambda s: load_response(s, [1.0], np.eye(6)[:, :2]).motion("m.z"),
     r"name the input: one of load 1, load 2"),
])
def test_bad_analysis_request_is_an_analysis_error(run, message):
    with pytest.raises(AnalysisError, match=message):
        run(_oscillator())


# --- the model file ---------------------------------------------------------

def _with_forcing(**forcing):
    return {"bodies": [{"name": "machine", "mass": 100.0, "inertia": [1, 2, 3],
                        "cog": [0, 0, 0.5]}],
            "isolators": [{"name": "k", "body_a": "machine", "point_a": [0, 0, 0],
                           "stiffness": [1e5] * 6, "loss_factor": 0.1}],
            "forcing": [{"name": "bearing", "frequency_hz": 3.0, **forcing}]}


def test_model_file_point_load_is_its_cog_equivalent():
    system = vibiso.load(_with_forcing(load={"body": "machine", "point": [0.5, 0, 0.5],
                                             "direction": [0, 0, 2]}, amplitude=50.0))
    assert system.forcing[0].excitation == {"machine.Fz": 50.0, "machine.My": -25.0}
    labelled = vibiso.load(_with_forcing(input={"machine.Fz": 1.0, "machine.My": -0.5},
                                         amplitude=50.0))
    a, b = vibiso.check_forcing(system)[0], vibiso.check_forcing(labelled)[0]
    assert a.transmitted == pytest.approx(b.transmitted, rel=1e-12)
    moment = vibiso.load(_with_forcing(load={"body": "machine", "point": [9, 9, 9],
                                             "direction": [1, 0, 0], "kind": "moment"}))
    assert moment.forcing[0].excitation == {"machine.Mx": 1.0}


@pytest.mark.parametrize("load, message", [
    ({"body": "machin", "point": [0, 0, 0], "direction": [0, 0, 1]},
     r'forcing\[0\] "bearing"\.load\.body: unknown body "machin" \(did you mean "machine"\?\)'),
    ({"body": "machine", "piont": [0, 0, 0], "direction": [0, 0, 1]},
     r'forcing\[0\]\.load\.piont: unknown key \(did you mean "point"\?\)'),
    ({"body": "machine", "point": [0, 0, 0], "direction": [0, 0, 0]},
     r"load\.direction: must not be the zero vector"),
    ({"body": "machine", "point": [0, 0, 0], "direction": [0, 0, 1], "kind": "torque"},
     r'load\.kind: expected "force" or "moment"'),
])
def test_model_file_bad_point_load(load, message):
    with pytest.raises(ModelError, match=message):
        vibiso.load(_with_forcing(load=load))


def test_model_file_takes_one_of_input_and_load():
    load = {"body": "machine", "point": [0, 0, 0], "direction": [0, 0, 1]}
    for forcing in ({}, {"input": "machine.Fz", "load": load}):
        with pytest.raises(ModelError, match=r'forcing\[0\] "bearing"\.input: give exactly '
                                             r"one of input .* or load"):
            vibiso.load(_with_forcing(**forcing))


def test_model_file_doc_lists_every_point_load_key():
    from vibiso.io.schema import PointLoadEntry

    text = (Path(__file__).resolve().parents[2] / "docs" / "model-file.md").read_text()
    for key in (*PointLoadEntry.model_fields, "load"):
        assert f"`{key}`" in text, key


# --- docs -------------------------------------------------------------------

def test_docs_example_prints_what_the_page_says(monkeypatch):
    """docs/excitation.md: the example's printed numbers are the page's."""
    root = Path(__file__).resolve().parents[2]
    monkeypatch.chdir(root)
    text = (root / "docs" / "excitation.md").read_text()
    (code,) = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    (printed,) = re.findall(r"```text\n(.*?)```", text, flags=re.S)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "docs/excitation.md", "exec"), {})
    assert out.getvalue() == printed
    assert "33 N reaches the deck" in text and "peaks at 950 rpm" in text
