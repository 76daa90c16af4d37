"""The model file's [[shock]], [[points]] and max_shock_deflection: built, and refused in place."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

from vibiso import ModelError
from vibiso.analysis.shock import run_shock_cases
from vibiso.model.pulses import Pulse, Record

RAFTED = Path(__file__).resolve().parents[2] / "examples" / "paper_rafted.toml"


def _model(**extra):
    data = tomllib.loads(RAFTED.read_text(encoding="utf-8"))
    data.update(extra)
    return data


def test_points_cases_and_clearances_are_built(tmp_path):
    record = tmp_path / "drop.csv"
    record.write_text("time_ms,acceleration_g\n0,0\n2,10\n4,0\n", encoding="utf-8")
    data = _model(points=[{"name": "flange", "body": "machine", "position": [1.0, 0.5, 0.75],
                           "sway_space": 0.02}],
                  shock=[{"name": "half-sine", "pulse": "half-sine", "peak_g": 15,
                          "duration_s": 0.011, "direction": "z", "end_s": 0.5},
                         {"name": "measured", "record": "drop.csv", "direction": [1, 0, 1]}])
    data["isolators"][0]["max_shock_deflection"] = [0.01, 0.02, 0.02]
    path = tmp_path / "model.toml"
    system = _load(data, tmp_path)
    assert str(path).startswith(str(tmp_path))
    assert [p.name for p in system.points] == ["flange"]
    assert system.points[0].sway_space == 0.02
    first, second = system.shock
    assert isinstance(first.excitation, Pulse) and first.excitation.peak_g == 15
    assert first.end_s == 0.5
    assert isinstance(second.excitation, Record)
    np.testing.assert_allclose(second.direction, [2**-0.5, 0, 2**-0.5, 0, 0, 0])
    np.testing.assert_allclose(system.isolators[0].max_shock_deflection, [0.01, 0.02, 0.02])
    results = run_shock_cases(system)
    assert [r.name for r in results] == ["half-sine", "measured"]
    step = results[0].times_s[1]
    assert 0.5 <= results[0].times_s[-1] < 0.5 + step


def _load(data, tmp_path):
    from vibiso.io.model_file import load_dict

    return load_dict(data, file=str(tmp_path / "model.toml"))


@pytest.mark.parametrize(("extra", "match"), [
    ({"shock": [{"name": "s", "pulse": "half-sine", "peak_g": 15}]},
     r'model.toml: shock\[0\] "s".duration_s: a pulse needs duration_s'),
    ({"shock": [{"name": "s", "pulse": "half-sine", "peak_g": 15, "duration_s": -0.011}]},
     r'shock\[0\] "s".duration_s: must be > 0, got -0.011'),
    ({"shock": [{"name": "s", "pulse": "halfsine", "peak_g": 15, "duration_s": 0.011}]},
     r'shock\[0\] "s".shape: unknown pulse shape .*did you mean "half-sine"'),
    ({"shock": [{"name": "s", "pulse": "half-sine", "peak_g": 1, "duration_s": 0.01,
                 "direction": "up"}]}, r'shock\[0\] "s".direction: unknown direction'),
    ({"shock": [{"name": "s", "pulse": "half-sine", "peak_g": 1, "duration_s": 0.01,
                 "end_s": -1.0}]}, r'shock\[0\] "s".end_s: must be > 0'),
    ({"shock": [{"name": "s"}]}, r'shock\[0\] "s".pulse: give a pulse .* or a record'),
    ({"shock": [{"name": "s", "record": "missing.csv"}]},
     r'shock\[0\] "s".record: .*missing.csv: cannot read the CSV file'),
    ({"shock": [{"name": "s", "record": "r.csv", "peak_g": 3}]},
     r'shock\[0\] "s".peak_g: peak_g describe a pulse'),
    ({"points": [{"name": "p", "body": "machin", "position": [0, 0, 0]}]},
     r'points\[0\] "p".body: unknown body "machin" \(did you mean "machine"\?\)'),
    ({"points": [{"name": "p", "body": "machine", "position": [0, 0, 0], "sway_space": 0}]},
     r'points\[0\] "p".sway_space: a clearance must be > 0'),
    ({"shock": [{"name": "s", "pulse": "half-sine", "peak_g": 1, "duration_s": 0.01,
                 "speed": 3}]}, r"speed"),
])
def test_bad_shock_entries(tmp_path, extra, match):
    with pytest.raises(ModelError, match=match):
        _load(_model(**extra), tmp_path)


def test_bad_record_file_names_the_csv_line(tmp_path):
    (tmp_path / "r.csv").write_text("time_s,acceleration_g\n0,0\n0.002,1\n0.001,0\n",
                                    encoding="utf-8")
    with pytest.raises(ModelError, match=r'shock\[0\] "s".record: .*r.csv: line 4, column '
                                         r"time_s: time 0.001 is not after"):
        _load(_model(shock=[{"name": "s", "record": "r.csv"}]), tmp_path)


def test_bad_clearance_on_an_isolator(tmp_path):
    data = _model()
    data["isolators"][1]["max_shock_deflection"] = -1.0
    with pytest.raises(ModelError, match=r'isolators\[1\] "U2".max_shock_deflection: a '
                                         r"clearance must be > 0"):
        _load(data, tmp_path)
    data = _model()
    data["isolators"][1]["lower_max_shock_deflection"] = 0.01
    with pytest.raises(ModelError, match=r'isolators\[1\] "U2".lower_max_shock_deflection: '
                                         r"only a two-stage isolator"):
        _load(data, tmp_path)
