"""Shock pulses and records: shapes against their formulas, velocity changes, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from vibiso import ModelError, Pulse, Record, read_record
from vibiso.model.units import GRAVITY

T = 0.011


@pytest.mark.parametrize(("pulse", "velocity_g_s"), [
    (Pulse("half-sine", 15, T), 15 * 2 * T / np.pi),
    (Pulse("haversine", 15, T), 15 * T / 2),
    (Pulse("sawtooth", 15, T), 15 * T / 2),
    (Pulse("trapezoid", 15, T, rise_s=0.002, fall_s=0.003), 15 * (T - 0.0025)),
    (Pulse("double-half-sine", 15, T, second_duration_s=0.03), 0.0),
])
def test_velocity_change_is_the_area_of_the_formula(pulse, velocity_g_s):
    """The area under each pulse (its velocity change) against the shape's closed form."""
    area, _ = quad(pulse.acceleration_at, 0, pulse.end_s, points=pulse.breakpoints_s,
                   limit=200, epsabs=1e-12)
    assert area == pytest.approx(velocity_g_s * GRAVITY, rel=1e-8, abs=1e-10)


def test_shapes_at_chosen_times():
    A = 10 * GRAVITY
    assert Pulse("half-sine", 10, T).acceleration_at([T / 2, T / 6, -1e-3, 2 * T]) == \
        pytest.approx([A, A / 2, 0, 0])
    assert Pulse("haversine", 10, T).acceleration_at([T / 2, T / 4]) == pytest.approx([A, A / 2])
    assert Pulse("sawtooth", 10, T).acceleration_at([T / 4, T, T * 1.01]) == \
        pytest.approx([A / 4, A, 0])
    trap = Pulse("trapezoid", 10, T, rise_s=0.001, fall_s=0.002)
    assert trap.acceleration_at([0.0005, 0.005, T - 0.001]) == pytest.approx([A / 2, A, A / 2])
    assert trap.breakpoints_s == pytest.approx((0, 0.001, T - 0.002, T))
    double = Pulse("double-half-sine", 10, T, second_peak_g=-4, second_duration_s=0.02)
    assert double.acceleration_at([T / 2, T + 0.01]) == pytest.approx([A, -4 * GRAVITY])
    assert double.end_s == pytest.approx(T + 0.02)


def test_sample_is_a_record_on_a_uniform_grid():
    record = Pulse("half-sine", 15, T).sample(T / 100)
    assert isinstance(record, Record)
    assert len(record.times_s) == 101
    assert record.times_s[-1] == pytest.approx(T)
    assert record.acceleration[50] == pytest.approx(15 * GRAVITY)
    # a record resampled at its own step is itself
    again = record.sample(T / 100)
    np.testing.assert_allclose(again.acceleration, record.acceleration, atol=1e-9)


def test_record_is_linear_between_samples_and_zero_outside():
    record = Record([0.0, 1.0, 3.0], [0.0, 2.0, 6.0])
    assert record.acceleration_at([0.5, 2.0, 3.5, -1]) == pytest.approx([1, 4, 0, 0])
    assert record.peak == 6 and record.end_s == 3 and record.time_step_s == 1


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"shape": "half-sin", "peak_g": 1, "duration_s": T}, 'unknown pulse shape.*"half-sine"'),
    ({"shape": "half-sine", "peak_g": 1, "duration_s": -0.011}, r"duration_s: must be > 0"),
    ({"shape": "half-sine", "peak_g": 1, "duration_s": 0.0}, r"duration_s: must be > 0"),
    ({"shape": "half-sine", "peak_g": float("nan"), "duration_s": T}, "peak_g: .*finite"),
    ({"shape": "half-sine", "peak_g": 1, "duration_s": T, "rise_s": 0.001},
     "rise_s: applies only to a trapezoid"),
    ({"shape": "trapezoid", "peak_g": 1, "duration_s": T, "rise_s": 0.008, "fall_s": 0.005},
     "must not exceed duration_s"),
    ({"shape": "trapezoid", "peak_g": 1, "duration_s": T, "rise_s": -0.001},
     "rise_s: must be >= 0"),
    ({"shape": "double-half-sine", "peak_g": 1, "duration_s": T},
     "needs second_duration_s"),
])
def test_bad_pulse(kwargs, match):
    with pytest.raises(ModelError, match=match):
        Pulse(**kwargs)


@pytest.mark.parametrize(("times", "acc", "match"), [
    ([], [], "record.times_s: the record is empty"),
    ([0.0], [1.0], "1 sample"),
    ([0.0, 0.2, 0.1], [0, 1, 2], r"time must increase: sample 2 \(0.1 s\) is not after"),
    ([0.0, 0.1, 0.1], [0, 1, 2], "time must increase: sample 2"),
    ([0.0, 0.1], [0, 1, 2], "2 times but 3 accelerations"),
    ([0.0, float("inf")], [0, 1], "finite"),
])
def test_bad_record(times, acc, match):
    with pytest.raises(ModelError, match=match):
        Record(times, acc)


def _write(tmp_path, text, name="shock.csv"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_read_record_units(tmp_path):
    path = _write(tmp_path, "time_ms,acceleration_g\n0,0\n1,2\n2,0\n")
    record = read_record(path)
    assert record.times_s == pytest.approx([0, 1e-3, 2e-3])
    assert record.acceleration == pytest.approx([0, 2 * GRAVITY, 0])
    assert record.source == str(path)
    path = _write(tmp_path, "acceleration_m_s2,time_s\n5,0\n7,0.5\n", "si.csv")
    assert read_record(path).acceleration == pytest.approx([5, 7])


@pytest.mark.parametrize(("text", "match"), [
    ("time_s,acceleration_g\n0,0\n0.002,1\n0.001,2\n",
     r"shock.csv: line 4, column time_s: time 0.001 is not after the previous row's 0.002 "
     r"\(line 3\)"),
    ("time_s,acceleration_g\n", r"shock.csv: expected a header row"),
    ("", r"shock.csv: expected a header row"),
    ("time_s,acceleration_g\n0,1\n", r"shock.csv: the record has 1 row"),
    ("time_s,accel_g\n0,1\n1,2\n", r'shock.csv: unknown column "accel_g"'),
    ("time_s,time_ms,acceleration_g\n0,0,1\n1,1,2\n", r"2 \(time_s, time_ms\) time_s or time_ms"),
    ("time_s\n0\n1\n", r"no acceleration_g or acceleration_m_s2 column"),
    ("time_s,acceleration_g\n0,1\n1,x\n", r"line 3, column acceleration_g: \"x\" is not a number"),
])
def test_bad_record_file(tmp_path, text, match):
    path = _write(tmp_path, text)
    with pytest.raises(ModelError, match=match):
        read_record(path)
