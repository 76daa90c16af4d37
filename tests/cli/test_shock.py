"""`vibiso shock`: the analytic half-sine peak through the command line, cases, limits, errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tests.analysis.shock.test_transient import half_sine_peaks
from vibiso.cli import main
from vibiso.cli.shock import PULSE_CHOICES
from vibiso.model.pulses import PULSE_SHAPES
from vibiso.model.units import GRAVITY

MASS, K = 100.0, 4e5
SDOF = f"""
[[bodies]]
name = "m"
mass = {MASS}
inertia = [10.0, 12.0, 14.0]

[[isolators]]
name = "I"
body_a = "m"
point_a = [0.0, 0.0, 0.0]
stiffness = [{K}, {2 * K}, {3 * K}, 5e4, 6e4, 7e4]
max_shock_deflection = 0.004

[[points]]
name = "flange"
body = "m"
position = [0.0, 0.0, 0.0]
sway_space = [0.1, 0.1, 0.1]

[[shock]]
name = "drop"
pulse = "half-sine"
peak_g = 15
duration_s = 0.011
"""


def test_choices_are_the_pulse_shapes():
    assert PULSE_CHOICES == PULSE_SHAPES


@pytest.fixture
def model(tmp_path):
    path = tmp_path / "sdof.toml"
    path.write_text(SDOF, encoding="utf-8")
    return str(path)


def _json(capsys, *argv):
    assert main(["shock", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_pulse_peak_is_the_analytic_one(model, capsys):
    fn = np.sqrt(K / MASS) / (2 * np.pi)
    out = _json(capsys, model, "--pulse", "half-sine", "--peak-g", "15", "--duration-ms", "11",
                "--direction", "z", "--step-ms", str(1e3 / fn / 4000))
    (case,) = out["cases"]
    peak = next(p for p in case["peaks"] if p["quantity"] == "absolute acceleration"
                and p["label"] == "m.z")
    assert abs(peak["value"]) == pytest.approx(half_sine_peaks(fn * 0.011) * 15 * GRAVITY,
                                               rel=1e-4)
    assert case["method"] == "modal"
    # the mount's clearance of 4 mm is exceeded (the peak is near 11 mm), the point's is not
    (exceeded,) = case["exceedances"]
    assert (exceeded["kind"], exceeded["name"], exceeded["limit"]) == ("isolator", "I", 0.004)


def test_model_cases_by_default_and_the_text_table(model, capsys):
    out = _json(capsys, model)
    assert [c["name"] for c in out["cases"]] == ["drop"]
    assert main(["shock", model]) == 0
    text = capsys.readouterr().out
    assert "shock case drop" in text and "EXCEEDED: isolator I |pqr|" in text


def test_record(model, tmp_path, capsys):
    record = tmp_path / "r.csv"
    times = np.linspace(0, 0.011, 201)
    rows = "\n".join(f"{float(t)!r},{float(15 * np.sin(np.pi * t / 0.011))!r}" for t in times)
    record.write_text("time_s,acceleration_g\n" + rows + "\n", encoding="utf-8")
    by_record = _json(capsys, model, "--record", str(record), "--end-ms", "200")
    by_pulse = _json(capsys, model, "--pulse", "half-sine", "--peak-g", "15", "--duration-ms",
                     "11", "--end-ms", "200", "--step-ms", str(0.011e3 / 200))
    a = {p["label"]: p["value"] for p in by_record["cases"][0]["peaks"]}
    b = {p["label"]: p["value"] for p in by_pulse["cases"][0]["peaks"]}
    assert a["m.z"] == pytest.approx(b["m.z"], rel=1e-9)


@pytest.mark.parametrize(("argv", "match"), [
    (["--pulse", "half-sine", "--peak-g", "15"], "--pulse needs --duration-ms"),
    (["--pulse", "half-sine", "--peak-g", "15", "--duration-ms", "-11"],
     "duration_s: must be > 0"),
    (["--pulse", "half-sine", "--peak-g", "1", "--duration-ms", "11", "--direction", "q"],
     "unknown direction 'q'"),
    (["--peak-g", "3"], "--peak-g go with --pulse"),
    (["--pulse", "half-sine", "--peak-g", "1", "--duration-ms", "11", "--end-ms", "-5"],
     "end_s: must be > 0"),
])
def test_errors(model, capsys, argv, match):
    assert main(["shock", model, *argv]) == 1
    assert match in capsys.readouterr().err


def test_bad_record(model, tmp_path, capsys):
    record = tmp_path / "r.csv"
    record.write_text("time_s,acceleration_g\n0,0\n0.002,1\n0.001,0\n", encoding="utf-8")
    assert main(["shock", model, "--record", str(record)]) == 1
    assert "r.csv: line 4, column time_s" in capsys.readouterr().err
