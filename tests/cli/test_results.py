"""io/results: one writer per result type, strict JSON, CSV that reads back to the digit."""

import csv
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

import vibiso
from vibiso.errors import VibisoError
from vibiso.io.results import csv_table, finite, to_json, write_csv, write_json

ROOT = Path(__file__).resolve().parents[2]
TWO_STAGE = ROOT / "examples" / "paper_two_stage.toml"


def _reject(constant):
    raise AssertionError(f"not JSON: {constant}")


def test_finite_makes_every_undefined_number_null():
    value = {"a": [1.0, math.nan, np.float64(math.inf)], "b": (np.float32(-math.inf), 2),
             "c": "nan"}
    assert finite(value) == {"a": [1.0, None, None], "b": [None, 2], "c": "nan"}


def test_an_infinite_insertion_loss_is_null_in_json_and_inf_in_csv():
    """A zero isolated force (an exact cancellation) gives an infinite insertion loss."""
    loss = vibiso.InsertionLoss(frequencies_hz=np.array([1.0, 2.0]),
                                values_db=np.array([12.5, math.inf]), measure="force",
                                reference=np.array([1.0, 1.0]), isolated=np.array([0.05, 0.0]),
                                method="direct")
    stream = io.StringIO()
    write_json(loss, stream)
    data = json.loads(stream.getvalue(), parse_constant=_reject)
    assert data["values_db"] == [12.5, None] and data["type"] == "InsertionLoss"
    header, rows = csv_table(loss)
    assert header == ["frequency_hz", "insertion_loss_db", "reference", "isolated"]
    assert rows[1][1] == "inf" and float(rows[1][1]) == math.inf


def test_an_undefined_isolation_is_null(tmp_path):
    """Equal and opposite forces on machine and raft have no resultant: the isolation is
    undefined (nan in the API, null in JSON)."""
    model = (ROOT / "examples" / "paper_rafted.toml").read_text() + (
        '\n[[forcing]]\nname = "internal"\nfrequency_hz = 20.0\n'
        'input = { "machine.Fz" = 1.0, "raft.Fz" = -1.0 }\n')
    path = tmp_path / "model.toml"
    path.write_text(model)
    (check,) = vibiso.check_forcing(vibiso.load(path))
    assert math.isnan(check.isolation_db)
    stream = io.StringIO()
    write_json([check], stream)
    data = json.loads(stream.getvalue(), parse_constant=_reject)
    assert data["forcing"][0]["isolation_db"] is None
    assert data["forcing"][0]["summed_vertical_force"] == check.summed_vertical_force


def test_csv_numbers_read_back_to_the_last_digit():
    system = vibiso.load(TWO_STAGE)
    freq = np.geomspace(0.3, 300, 9)
    result = vibiso.frf(system, freq, ["machine.Fz", "machine.My"], ["machine.z", "I1.mass.x"],
                        kind="mobility")
    stream = io.StringIO()
    write_csv(result, stream)
    rows = list(csv.reader(io.StringIO(stream.getvalue())))
    body = np.array(rows[1:], dtype=float)
    assert body[:, 0].tolist() == freq.tolist()
    values = body[:, 1::2] + 1j * body[:, 2::2]
    assert values.tolist() == result.values.reshape(9, -1).tolist()   # output-major pairs
    assert rows[0][1:5] == ["machine.z/machine.Fz.re", "machine.z/machine.Fz.im",
                            "machine.z/machine.My.re", "machine.z/machine.My.im"]


def test_selected_outputs_keep_their_order_and_unknown_ones_are_named():
    system = vibiso.load(TWO_STAGE)
    result = vibiso.load_response(system, [5.0, 10.0], np.eye(system.ndof)[:, 2])
    data = to_json(result, outputs=["I3.lower.Fz", "machine.z"])
    assert data["outputs"] == ["I3.lower.Fz", "machine.z"]
    assert np.array(data["real"])[:, 1, 0].tolist() == result.values[:, 2, 0].real.tolist()
    with pytest.raises(vibiso.AnalysisError, match=r'unknown output "machine\.zz" \(did you '
                       r'mean "machine\.z"\?\)'):
        to_json(result, outputs=["machine.zz"])
    with pytest.raises(VibisoError, match=r"outputs select among the outputs of a harmonic or "
                       r"random response, not of Modes"):
        to_json(vibiso.solve_modes(system), outputs=["machine.z"])


def test_a_type_without_a_writer_is_refused_by_name():
    with pytest.raises(VibisoError, match=r"no JSON or CSV writer for dict; results that have "
                       r"one: Modes"):
        to_json({"a": 1})


def test_every_harmonic_view_writes_through_the_one_generic_writer():
    """FrequencyResponse, LoadResponse, OrderResponse and FoundationResponse are all
    HarmonicResponses: the same keys, plus their own."""
    system = vibiso.load(ROOT / "examples" / "paper_single_stage.toml")
    deck = vibiso.springs_foundation([iso.name for iso in system.isolators], [1e8, 1e8, 1e8],
                                     0.05)
    results = [vibiso.frf(system, [3.0], ["machine.Fz"], ["machine.z"]),
               vibiso.load_response(system, [3.0], np.eye(6)[:, 2]),
               vibiso.order_response(system, [600.0], vibiso.EngineOrder(2, "machine",
                                                                         force=[0, 0, 1])),
               vibiso.foundation_response(system, deck, [3.0], "machine.Fz")]
    for result in results:
        data = to_json(result)
        assert data["type"] == type(result).__name__
        assert {"method", "frequencies_hz", "outputs", "inputs", "real", "imag"} <= set(data)
        assert np.array_equal(np.array(data["real"]) + 1j * np.array(data["imag"]),
                              result.values)
        header, rows = csv_table(result)
        assert header[0] == "frequency_hz" and len(rows) == 1
