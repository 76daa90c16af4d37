"""`vibiso srs RECORD.csv`: the shock response spectrum of a record on the command line."""

from __future__ import annotations

import csv
import io
import json
import math

import numpy as np
import pytest

from vibiso.cli import main

T, PEAK_G = 0.011, 15.0


def _write_half_sine(path, rate=100e3):
    t = np.arange(round(T * rate) + 1) / rate
    lines = ["time_ms,acceleration_g"] + [
        f"{1e3 * float(x)!r},{PEAK_G * math.sin(math.pi * x / T)!r}" for x in t]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_srs_json_is_the_half_sine_shock_spectrum(tmp_path, capsys):
    """Undamped: the closed-form residual amplitude 2 rho |cos(pi / 2 rho)| / |1 - rho^2|
    of a half-sine (rho = 1 / (2 fn T)) at fn T = 0.25, and 1.768 A near fn T = 0.8."""
    path = _write_half_sine(tmp_path / "pulse.csv")
    assert main(["srs", str(path), "--q", "inf", "--freq", f"{0.25 / T}:{0.8 / T}:2",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    rho = 1 / (2 * 0.25)
    residual = 2 * rho * abs(math.cos(math.pi / (2 * rho))) / abs(1 - rho**2)
    assert out["acceleration_g"][0] == pytest.approx(PEAK_G * residual, rel=1e-3)
    assert out["acceleration_g"][1] == pytest.approx(PEAK_G * 1.7685, rel=2e-3)
    assert out["q"] is None  # inf is not JSON: null
    assert out["sample_rate_hz"] == pytest.approx(100e3)
    assert out["method"] == "ramp-invariant filter"
    wn = 2 * np.pi * np.array(out["frequency_hz"])
    np.testing.assert_allclose(out["pseudo_velocity_m_s"],
                               wn * np.array(out["relative_displacement_m"]), rtol=1e-12)


def test_srs_table_and_csv_default_grid(tmp_path, capsys):
    path = _write_half_sine(tmp_path / "pulse.csv", rate=20e3)
    assert main(["srs", str(path)]) == 0
    table = capsys.readouterr().out.splitlines()
    assert table[0].startswith(f"maximax SRS of {path}, Q = 10, sampled at 20000 Hz")
    assert len(table) == 2 + 121
    assert main(["srs", str(path), "--csv"]) == 0
    rows = list(csv.reader(io.StringIO(capsys.readouterr().out)))
    assert rows[0] == ["frequency_hz", "acceleration_m_s2", "acceleration_g",
                       "pseudo_velocity_m_s", "relative_displacement_m"]
    f = np.array([float(r[0]) for r in rows[1:]])
    assert len(f) == 121 and f[-1] <= 2000.0
    np.testing.assert_allclose(f[1:] / f[:-1], 2 ** (1 / 12))


def test_srs_of_a_coarse_record_warns_on_stderr(tmp_path, capsys):
    path = _write_half_sine(tmp_path / "pulse.csv", rate=2000.0)
    assert main(["srs", str(path), "--freq", "10:1000:5"]) == 0
    err = capsys.readouterr().err
    assert "vibiso: warning: record: sampled at 2000 Hz, 2 samples per period" in err


@pytest.mark.parametrize(("text", "message"), [
    ("time_s,accel_g\n0,1\n0.1,2\n", r'unknown column "accel_g" \(did you mean'),
    ("time_s,acceleration_g\n0,1\n0.1,2\n0.3,2\n", r"the SRS needs uniform sampling"),
    ("time_s,acceleration_g\n0,1\n0.1,2\n0.1,2\n", r"time 0\.1 is not after"),
])
def test_srs_bad_records_are_one_message_and_exit_1(tmp_path, capsys, text, message):
    import re

    path = tmp_path / "bad.csv"
    path.write_text(text)
    assert main(["srs", str(path), "--freq", "1:10:3"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("vibiso: error: ") and re.search(message, err), err


def test_srs_grid_must_start_above_zero(tmp_path, capsys):
    path = _write_half_sine(tmp_path / "pulse.csv", rate=20e3)
    assert main(["srs", str(path), "--freq", "0:100:5"]) == 1
    assert "--freq: the SRS grid is log-spaced, so START must be > 0 Hz" in \
        capsys.readouterr().err
    assert main(["srs", str(path), "--freq", "1:100"]) == 1
    assert "--freq: expected START:STOP:N" in capsys.readouterr().err


def test_srs_q_must_be_a_number_above_a_half(tmp_path, capsys):
    path = _write_half_sine(tmp_path / "pulse.csv", rate=20e3)
    with pytest.raises(SystemExit):
        main(["srs", str(path), "--q", "0.3"])
    assert "expected a number > 0.5" in capsys.readouterr().err
