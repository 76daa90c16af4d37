"""`vibiso sensitivities`: the API's derivatives through the one JSON/CSV writer, and a
derivative checked against a central difference of the command's own values."""

import csv
import io
import json
from pathlib import Path

import numpy as np
import pytest

import vibiso
from vibiso.cli import main

MODEL = str(Path(__file__).resolve().parents[2] / "examples" / "inclined_mounts.toml")


def test_json_is_the_api_to_the_last_digit(capsys):
    assert main(["sensitivities", MODEL, "--input", "machine.Fz", "--freq", "10:30:3",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    api = vibiso.sensitivities(vibiso.ParametrisedModel.read(MODEL), frequencies_hz=[10, 20, 30],
                               inputs={"machine.Fz": 1.0})
    assert data["type"] == "Sensitivities" and data["parameters"] == list(api.parameters)
    np.testing.assert_array_equal(data["d_natural_hz"], api.d_natural_hz)
    np.testing.assert_array_equal(data["d_static_forces"], api.d_static_forces)
    got = np.array(data["d_transmitted"]["real"]) + 1j * np.array(data["d_transmitted"]["imag"])
    np.testing.assert_array_equal(got, api.d_transmitted)


def test_csv_derivative_is_a_central_difference_of_the_frequencies(capsys):
    """d f1 / d beta from the CSV against (f1(beta + h) - f1(beta - h)) / 2h of the modes
    the --set option gives."""
    assert main(["sensitivities", MODEL, "--parameter", "beta", "--no-static", "--csv"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    first = next(r for r in rows if r["quantity"] == "natural_hz" and r["item"] == "mode 2")
    beta = vibiso.ParametrisedModel.read(MODEL).parameters["beta"]
    h = 1e-4
    up, down = (vibiso.solve_modes(vibiso.load(MODEL,
                                               parameters={"beta": beta + s})).frequencies_hz[1]
                for s in (h, -h))
    assert float(first["derivative"]) == pytest.approx((up - down) / (2 * h), rel=1e-6)


@pytest.mark.parametrize(("argv", "message"), [
    (["--freq", "1:2:2"], "--freq and --input go together"),
    (["--parameter", "betta"], 'betta'),
])
def test_bad_options(capsys, argv, message):
    assert main(["sensitivities", MODEL, *argv]) == 1
    assert message in capsys.readouterr().err
