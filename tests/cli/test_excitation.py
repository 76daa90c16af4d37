"""`vibiso response`, `unbalance` and `orders`: the API's numbers to the last digit, and
clear messages for bad options."""

import csv
import io
import json
import re
from pathlib import Path

import numpy as np
import pytest

import vibiso
from vibiso.cli import main

ROOT = Path(__file__).resolve().parents[2]
GENSET = str(ROOT / "examples" / "genset_on_raft.toml")
TWO_STAGE = str(ROOT / "examples" / "paper_two_stage.toml")


@pytest.fixture(scope="module")
def genset():
    return vibiso.load(GENSET)


def run(capsys, *argv: str) -> str:
    assert main(list(argv)) == 0
    return capsys.readouterr().out


def complex_values(data) -> np.ndarray:
    return np.array(data["real"]) + 1j * np.array(data["imag"])


def test_response_to_a_bearing_force_is_docs_excitation_example(capsys, genset):
    """docs/excitation.md: 500 N at the bearing, 25 Hz: 32.7 N reaches the deck (sum |Fz|)."""
    table = run(capsys, "response", GENSET, "--force", "genset:1.1,0,0.9:0,0,500",
                "--freq", "25:25:1").splitlines()
    assert table[1].split() == ["f", "(Hz)", "sum|Fx|", "sum|Fy|", "sum|Fz|"]
    assert float(table[2].split()[3]) == pytest.approx(32.7, abs=0.05)
    data = json.loads(run(capsys, "response", GENSET, "--force", "genset:1.1,0,0.9:0,0,500",
                          "--freq", "25:25:1", "--json"))
    bearing = vibiso.PointLoad("genset", [1.1, 0.0, 0.9], [0, 0, 1], amplitude=500.0)
    api = vibiso.load_response(genset, [25.0], bearing)
    assert data["type"] == "LoadResponse" and data["inputs"] == ["load case"]
    assert data["outputs"] == list(api.outputs)
    assert np.array_equal(complex_values(data), api.values)


def test_response_load_case_sums_cog_loads_forces_and_moments(capsys, genset):
    f = np.geomspace(2, 120, 7)
    out = run(capsys, "response", GENSET, "--input", "genset.Fz=300", "--input", "raft.My",
              "--force", "genset:-1,0.4,1.2:10,0,-20", "--moment", "genset:0,0,75",
              "--freq", "2:120:7", "--log", "--output", "genset.z", "--output", "L3.Fz",
              "--output", "U2.force.p", "--csv")
    rows = list(csv.reader(io.StringIO(out)))
    header, body = rows[0], np.array(rows[1:], dtype=float)
    case = [vibiso.PointLoad("genset", genset.body("genset").cog, [0, 0, 1], amplitude=300.0),
            vibiso.PointLoad("raft", genset.body("raft").cog, [0, 1, 0], kind="moment"),
            vibiso.PointLoad("genset", [-1, 0.4, 1.2], [10, 0, -20],
                             amplitude=np.hypot(10, 20)),
            vibiso.PointLoad("genset", [0, 0, 0], [0, 0, 1], kind="moment", amplitude=75.0)]
    api = vibiso.load_response(genset, f, case)
    assert header == ["frequency_hz", *(f"{o}/load case.{p}" for o in
                                        ("genset.z", "L3.Fz", "U2.force.p") for p in ("re", "im"))]
    assert body[:, 0].tolist() == f.tolist()
    for n, label in enumerate(("genset.z", "L3.Fz", "U2.force.p")):
        expected = api.select(label, "load")
        np.testing.assert_allclose(body[:, 1 + 2 * n] + 1j * body[:, 2 + 2 * n], expected,
                                   rtol=1e-13, atol=1e-13 * np.abs(expected).max())


def test_unbalance_against_speed_matches_the_api(capsys, genset):
    rotor = vibiso.Unbalance("genset", [0.6, 0.0, 0.9], [1, 0, 0], 0.01, phase_deg=30.0)
    rpm = np.linspace(300, 1800, 6)
    api = vibiso.unbalance_response(genset, rpm, rotor)
    data = json.loads(run(capsys, "unbalance", GENSET, "--unbalance",
                          "genset:0.6,0,0.9:1,0,0:0.01:30", "--speed", "300:1800:6", "--json"))
    assert data["speeds_rpm"] == rpm.tolist()
    assert data["frequencies_hz"] == (rpm / 60).tolist()
    assert np.array_equal(complex_values(data), api.values)
    table = run(capsys, "unbalance", GENSET, "--unbalance", "genset:0.6,0,0.9:1,0,0:0.01:30",
                "--speed", "300:1800:6", "--output", "genset.y").splitlines()
    assert table[1].split()[:2] == ["speed", "(rpm)"]
    np.testing.assert_allclose([float(line.split()[1]) for line in table[2:]],
                               np.abs(api.motion("genset.y")), rtol=1e-5)


def test_unbalance_far_above_resonance_is_me_omega2_over_m(capsys):
    """A rotor spinning far above the mounting's modes moves its machine by m e / M."""
    data = json.loads(run(capsys, "unbalance", TWO_STAGE, "--unbalance",
                          "machine:0,0,0:1,0,0:0.5", "--speed", "60000:60000:1", "--json",
                          "--output", "machine.y"))
    y = complex_values(data)[0, 0, 0]
    assert abs(y) == pytest.approx(0.5 / 10000.0, rel=1e-3)


def test_orders_json_and_rms_table_match_the_api(capsys, genset):
    orders = [vibiso.EngineOrder(1, "genset", force=[0, 150, 150]),
              vibiso.EngineOrder(2, "genset", force=[0, 0, 600], moment=[400, 0, 0],
                                 point=[0.2, 0.0, 0.9])]
    rpm = np.linspace(1000, 1500, 3)
    api = vibiso.order_response(genset, rpm, orders)
    argv = ["orders", GENSET, "--order", "1:genset:0,150,150", "--order",
            "2:genset:0,0,600:400,0,0:0.2,0,0.9", "--speed", "1000:1500:3"]
    data = json.loads(run(capsys, *argv, "--json"))
    assert data["type"] == "OrderResponse" and data["inputs"] == ["order 1", "order 2"]
    assert data["order_frequencies_hz"] == api.order_frequencies_hz.tolist()
    assert np.array_equal(complex_values(data), api.values)
    table = run(capsys, *argv).splitlines()
    rms = api.rms_transmitted()[:, :, 2].sum(axis=1)
    np.testing.assert_allclose([float(line.split()[3]) for line in table[2:]], rms, rtol=1e-5)
    table = run(capsys, *argv, "--output", "genset.z").splitlines()
    np.testing.assert_allclose([float(line.split()[1]) for line in table[2:]],
                               api.rms_motion("genset.z"), rtol=1e-5)


@pytest.mark.parametrize(("argv", "message"), [
    (["response", GENSET, "--freq", "1:2:2"], r"give the load: --input LOAD\[=AMPLITUDE\]"),
    (["response", GENSET, "--force", "genset:1,0:0,0,1", "--freq", "1:2:2"],
     r'--force \(the point\): expected 3 finite numbers .* got "1,0"'),
    (["response", GENSET, "--force", "genset:0,0,1", "--freq", "1:2:2"],
     r'--force: expected BODY:X,Y,Z:FX,FY,FZ \(e\.g\. genset:1\.1,0,0\.9:0,0,500\)'),
    (["response", GENSET, "--force", "gen:0,0,1:0,0,1", "--freq", "1:2:2"],
     r'unknown body "gen"'),
    (["response", GENSET, "--moment", "genset:0,0,0", "--freq", "1:2:2"],
     r"--moment on genset: the moment is zero"),
    (["response", GENSET, "--input", "genset.Fq", "--freq", "1:2:2"],
     r'unknown input "genset\.Fq" \(did you mean "genset\.Fz"\?\)'),
    (["response", GENSET, "--input", "genset.Fz", "--freq", "1:2:2", "--output", "genset.zz"],
     r'unknown output "genset\.zz"'),
    (["unbalance", GENSET, "--unbalance", "genset:0,0,0:1,0,0", "--speed", "300:900:3"],
     r"--unbalance: expected BODY:X,Y,Z:AX,AY,AZ:ME\[:PHASE_DEG\]"),
    (["unbalance", GENSET, "--unbalance", "genset:0,0,0:1,0,0:-1", "--speed", "300:900:3"],
     r"mass_eccentricity"),
    (["unbalance", GENSET, "--unbalance", "genset:0,0,0:1,0,0:0.1", "--speed", "0:900:3"],
     r"--speed: .*must be > 0 rpm"),
    (["unbalance", GENSET, "--unbalance", "genset:0,0,0:1,0,0:0.1", "--speed", "300:900"],
     r"--speed: expected START:STOP:N"),
    (["orders", GENSET, "--order", "two:genset:0,0,1", "--speed", "300:900:3"],
     r'--order \(the order\): expected a finite number \(e\.g\. 2\), got "two"'),
    (["orders", GENSET, "--order", "2:genset", "--speed", "300:900:3"],
     r"--order: expected ORDER:BODY:FX,FY,FZ\[:MX,MY,MZ\[:X,Y,Z\]\]"),
])
def test_bad_options_are_one_message(capsys, argv, message):
    assert main(argv) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vibiso: error: ")
    assert re.search(message, lines[0]), lines[0]
