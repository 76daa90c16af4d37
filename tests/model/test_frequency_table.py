"""Frequency-dependent isolators against closed forms with k(f)."""

import dataclasses

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.signal import argrelmax

import vibiso
from vibiso.errors import FrequencyTableWarning
from vibiso.model.frequency_table import FrequencyTable

M, K = 250.0, 4e6  # fn = 20.13 Hz
TABLE_HZ = np.array([5.0, 20.0, 80.0, 320.0])
TABLE_RATIO = np.array([1.0, 1.4, 2.0, 2.6])
TABLE_LOSS = np.array([0.05, 0.08, 0.12, 0.12])


def _table_ratio(f):
    """The log-log interpolation, written out again."""
    return np.exp(np.interp(np.log(f), np.log(TABLE_HZ), np.log(TABLE_RATIO)))


def _oscillator(table=None, loss_factor=0.0):
    body = vibiso.RigidBody("m", M, [1.0, 1.0, 1.0])
    spring = vibiso.Isolator("k", "m", [0, 0, 0], [K, K, K, 1e4, 1e4, 1e4],
                             loss_factor=loss_factor, table=table)
    return vibiso.System((body,), (spring,))


def test_constant_table_reproduces_the_frequency_independent_results_exactly(two_stage):
    damped = [dataclasses.replace(iso, loss_factor=0.1) for iso in two_stage.isolators]
    plain = vibiso.System(two_stage.bodies, tuple(damped))
    tabled = vibiso.System(two_stage.bodies, tuple(
        dataclasses.replace(iso, table=FrequencyTable.constant(0.1)) for iso in damped))
    # the same solver path for both: the table must change nothing, to the bit
    f = np.array([1.0])  # inside the one-point table: no extrapolation
    a = vibiso.frf(plain, f, ["machine.Fz", "machine.Mx"], list(plain.dof_labels), method="direct")
    b = vibiso.frf(tabled, f, ["machine.Fz", "machine.Mx"], list(plain.dof_labels), method="direct")
    np.testing.assert_array_equal(a.values, b.values)
    wide = np.geomspace(0.5, 2000, 300)
    with pytest.warns(FrequencyTableWarning):
        b = vibiso.transmitted_forces(tabled, wide, "machine.Fz", method="direct")
    a = vibiso.transmitted_forces(plain, wide, "machine.Fz", method="direct")
    # to rounding: a tabled force is K* applied to the deflection, a plain one a fixed map
    np.testing.assert_allclose(a.values, b.values, rtol=1e-13, atol=1e-16 * np.abs(a.values).max())
    np.testing.assert_array_equal(vibiso.solve_modes(plain).frequencies_hz,
                                  vibiso.solve_modes(tabled).frequencies_hz)


def test_frf_follows_the_table_stiffness_and_loss_factor():
    table = FrequencyTable(TABLE_HZ, TABLE_RATIO, TABLE_LOSS)
    f = np.geomspace(6.0, 300.0, 101)
    w = 2 * np.pi * f
    eta = np.interp(f, TABLE_HZ, TABLE_LOSS)
    expected = 1 / (K * _table_ratio(f) * (1 + 1j * eta) - w**2 * M)
    got = vibiso.frf(_oscillator(table), f, ["m.Fz"], ["m.z"]).values[:, 0, 0]
    np.testing.assert_allclose(got, expected, rtol=1e-12)
    forces = vibiso.transmitted_forces(_oscillator(table), f, "m.Fz").component("Fz")[:, 0]
    np.testing.assert_allclose(forces, K * _table_ratio(f) * (1 + 1j * eta) * expected,
                               rtol=1e-12)


def test_a_rising_stiffness_shifts_the_resonance_where_the_table_says():
    """Undamped: the peak is where w^2 m = k r(f), not at the static sqrt(k/m)."""
    table = FrequencyTable(TABLE_HZ, TABLE_RATIO, np.zeros(4))
    static_fn = np.sqrt(K / M) / (2 * np.pi)
    dynamic_fn = brentq(lambda f: (2 * np.pi * f) ** 2 * M - K * _table_ratio(f), 5.0, 300.0)
    f = np.geomspace(10, 60, 20001)
    h = np.abs(vibiso.frf(_oscillator(table), f, ["m.Fz"], ["m.z"]).values[:, 0, 0])
    peak = f[argrelmax(h)[0]]
    assert peak == pytest.approx([dynamic_fn], rel=1e-4)
    assert dynamic_fn > 1.1 * static_fn


def test_outside_the_table_the_end_values_are_held_with_one_warning():
    table = FrequencyTable(TABLE_HZ, TABLE_RATIO, TABLE_LOSS)
    f = np.array([0.0, 1.0, 2.0, 1000.0, 5000.0])
    with pytest.warns(FrequencyTableWarning, match=r"k: 4 of 5 frequencies are outside") as seen:
        got = vibiso.frf(_oscillator(table), f, ["m.Fz"], ["m.z"]).values[:, 0, 0]
    assert len(seen) == 1
    w = 2 * np.pi * f
    ratio = np.array([1.0, 1.0, 1.0, 2.6, 2.6])   # static at 0 Hz, then the ends
    eta = np.array([0.0, 0.05, 0.05, 0.12, 0.12])  # no hysteresis at 0 Hz
    np.testing.assert_allclose(got, 1 / (K * ratio * (1 + 1j * eta) - w**2 * M), rtol=1e-12)


def test_modes_at_a_reference_frequency():
    table = FrequencyTable(TABLE_HZ, TABLE_RATIO, TABLE_LOSS)
    static = vibiso.solve_modes(_oscillator(table)).frequencies_hz
    at_80 = vibiso.solve_modes(_oscillator(table), reference_hz=80.0).frequencies_hz
    np.testing.assert_allclose(at_80, static * np.sqrt(2.0), rtol=1e-12)  # ratio 2 at 80 Hz


def test_a_full_matrix_stays_symmetric_and_definite():
    rng = np.random.default_rng(5)
    b = rng.normal(size=(6, 6))
    stiffness = (b @ b.T + np.eye(6)) * 1e5
    table = FrequencyTable([10.0, 100.0], rng.uniform(1, 2, size=(2, 6)),
                           rng.uniform(0, 0.2, size=(2, 6)))
    iso = vibiso.Isolator("k", "m", [0, 0, 0], stiffness, table=table)
    from vibiso.engine.elements import element_stiffness
    k = element_stiffness(iso, 2 * np.pi * np.array([30.0]))[0]
    np.testing.assert_allclose(k, k.T, rtol=1e-14)
    assert np.linalg.eigvalsh(k.real).min() > 0
    assert np.linalg.eigvalsh(k.imag).min() >= -1e-9 * np.abs(k.imag).max()


def _model(table):
    return {"bodies": [{"name": "m", "mass": M, "inertia": [1.0, 1.0, 1.0]}],
            "isolators": [{"name": "k", "body_a": "m", "point_a": [0, 0, 0],
                           "stiffness": [K, K, K, 1e4, 1e4, 1e4], "loss_factor": 0.03,
                           "frequency_table": table}]}


def test_inline_tables_of_ratio_or_absolute_stiffness_agree():
    by_ratio = vibiso.load(_model({"frequency_hz": TABLE_HZ.tolist(),
                                   "stiffness_ratio": TABLE_RATIO.tolist()}))
    absolute = [[K * r] * 3 + [1e4 * r] * 3 for r in TABLE_RATIO]
    by_value = vibiso.load(_model({"frequency_hz": TABLE_HZ.tolist(), "stiffness": absolute}))
    for system in (by_ratio, by_value):
        table = system.isolators[0].table
        np.testing.assert_allclose(table.ratio, np.repeat(TABLE_RATIO[:, None], 6, 1), rtol=1e-15)
        np.testing.assert_array_equal(table.loss_factor, 0.03)  # the isolator's own


def test_csv_table_relative_to_the_model_file(tmp_path):
    (tmp_path / "tables").mkdir()
    (tmp_path / "tables" / "mount.csv").write_text(
        "frequency_hz, ratio_p, stiffness_q, loss_factor\n"
        "5, 1.0, 4e6, 0.05\n20, 1.4, 6e6, 0.08\n80, 2.0, 8e6, 0.12\n")
    model = tmp_path / "m.toml"
    model.write_text(f"""
[[bodies]]
name = "m"
mass = {M}
inertia = [1.0, 1.0, 1.0]
[[isolators]]
name = "k"
body_a = "m"
point_a = [0.0, 0.0, 0.0]
stiffness = [{K}, {K}, {K}, 1e4, 1e4, 1e4]
loss_factor = 0.02
frequency_table = {{ file = "tables/mount.csv" }}
""")
    table = vibiso.load(model).isolators[0].table
    np.testing.assert_array_equal(table.frequencies_hz, [5, 20, 80])
    np.testing.assert_allclose(table.ratio[:, 0], [1.0, 1.4, 2.0])
    np.testing.assert_allclose(table.ratio[:, 1], [1.0, 1.5, 2.0])   # 4e6 ... 8e6 over K
    np.testing.assert_array_equal(table.ratio[:, 2:], 1.0)
    np.testing.assert_array_equal(table.loss_factor, np.repeat([[0.05], [0.08], [0.12]], 6, 1))


@pytest.mark.parametrize(("table", "message"), [
    ({"frequency_hz": [10.0, 5.0], "stiffness_ratio": [1.0, 1.2]},
     r'isolators\[0\] "k".frequency_table.frequency_hz: frequencies must be > 0 Hz and strictly'),
    ({"frequency_hz": [10.0, 20.0], "stiffness_ratio": [1.0, 1.2, 1.3]},
     r"frequency_table.stiffness_ratio: expected 2 values .* got shape \(3,\)"),
    ({"frequency_hz": [10.0, 20.0], "stiffness_ratio": [1.0, -1.0]},
     r"frequency_table.stiffness_ratio: stiffness ratios must be > 0"),
    ({"frequency_hz": [10.0, 20.0], "loss_factor": [0.1, -0.1]},
     r"frequency_table.loss_factor: loss factors must be >= 0"),
    ({"frequency_hz": [10.0], "stiffness_ratio": [1.0], "stiffness": [[1.0] * 6]},
     r"frequency_table.stiffness: give stiffness_ratio or stiffness, not both"),
    ({"stiffness_ratio": [1.0]}, r"frequency_table.frequency_hz: give file, or frequency_hz"),
    ({"file": "no-such.csv"}, r"frequency_table.file: cannot read the frequency table"),
    ({"file": "x.csv", "frequency_hz": [1.0]}, r"frequency_table.file: give a file or the "
                                                r"values inline, not both"),
    ({"frequency_hz": [10.0], "stifness_ratio": [1.0]},
     r'frequency_table.stifness_ratio: unknown key \(did you mean "stiffness_ratio"\?\)'),
])
def test_bad_tables(table, message):
    with pytest.raises(vibiso.ModelError, match=message):
        vibiso.load(_model(table))


def test_bad_csv_header(tmp_path):
    (tmp_path / "t.csv").write_text("frequency_hz,ratio_x\n10,1.0\n")
    path = tmp_path / "m.toml"
    path.write_text(
        '[[bodies]]\nname = "m"\nmass = 1.0\ninertia = [1.0, 1.0, 1.0]\n'
        '[[isolators]]\nname = "k"\nbody_a = "m"\npoint_a = [0.0, 0.0, 0.0]\n'
        'stiffness = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\nfrequency_table = { file = "t.csv" }\n')
    with pytest.raises(vibiso.ModelError, match=r'"k".frequency_table.file: .*t.csv: unknown '
                                                r'column "ratio_x" \(did you mean "ratio_'):
        vibiso.load(path)
