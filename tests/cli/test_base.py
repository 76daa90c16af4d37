"""`vibiso base` and `vibiso random`: the API's numbers, a closed form, and bad options."""

import csv
import io
import json
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

import vibiso
from vibiso.cli import main

ROOT = Path(__file__).resolve().parents[2]
GENSET = str(ROOT / "examples" / "genset_on_raft.toml")


@pytest.fixture(scope="module")
def genset():
    return vibiso.load(GENSET)


def run(capsys, *argv: str) -> str:
    assert main(list(argv)) == 0
    return capsys.readouterr().out


def complex_values(data) -> np.ndarray:
    return np.array(data["real"]) + 1j * np.array(data["imag"])


def genset_vertical(f: float) -> tuple[complex, complex]:
    """``(z_genset, z_raft) / z_ground`` of examples/genset_on_raft.toml, a closed form.

    Every mount is vertical (its axis p along z) and the mounts stand symmetrically about
    the CoGs' vertical line, so vertical motion is its own two-mass chain: the genset
    (3000 kg) on six upper mounts (1.26e6 N/m each, loss factor 0.1) on the raft (1500 kg)
    on four lower mounts (1.2e6 N/m, 0.08) on the moving ground, hysteretic damping::

        (k1 - w^2 m1) z1 = k1 z2,   (k1 + k2 - w^2 m2) z2 - k1 z1 = k2 zg
    """
    m1, m2 = 3000.0, 1500.0
    k1, k2 = 6 * 1.26e6 * (1 + 0.1j), 4 * 1.2e6 * (1 + 0.08j)
    w2 = (2 * np.pi * f) ** 2
    upper = k1 / (k1 - w2 * m1)                  # z1 / z2
    raft = k2 / (k1 + k2 - w2 * m2 - k1 * upper)  # z2 / zg
    return upper * raft, raft


def white_rms(integrand, psd: float, low: float, high: float) -> float:
    """``sqrt(integral of |H|^2 S df)`` by adaptive quadrature, split at the two modes
    (4.5 and 15.9 Hz) of :func:`genset_vertical`."""
    value, _ = quad(lambda f: integrand(f) * psd, low, high, points=[4.5, 15.9], limit=500,
                    epsabs=0.0, epsrel=1e-10)
    return float(np.sqrt(value))


ONE_MASS = """
[[bodies]]
name = "m"
mass = 200.0
inertia = [20.0, 20.0, 20.0]
[[isolators]]
name = "k"
body_a = "m"
point_a = [0.0, 0.0, 0.0]
stiffness = [8.0e5, 1.0e6, 1.1e6, 1.0e5, 1.1e5, 1.2e5]
damping = [400.0, 400.0, 400.0, 10.0, 10.0, 10.0]
"""


def test_transmissibility_of_one_mass_is_the_closed_form(tmp_path, capsys):
    """|(k + i w c) / (k - w^2 m + i w c)| along the spring's axis p = global z."""
    model = tmp_path / "one.toml"
    model.write_text(ONE_MASS)
    table = run(capsys, "base", str(model), "--freq", "1:40:9").splitlines()
    assert "m.z/ground.z" in table[1]
    column = table[1].split().index("m.z/ground.z") - 1   # "f (Hz)" is two words
    f = np.linspace(1, 40, 9)
    w = 2 * np.pi * f
    k, c, m = 8.0e5, 400.0, 200.0
    expected = np.abs((k + 1j * w * c) / (k - w ** 2 * m + 1j * w * c))
    np.testing.assert_allclose([float(line.split()[column]) for line in table[2:]], expected,
                               rtol=1e-5)


def test_transmissibility_json_matches_the_api(capsys, genset):
    data = json.loads(run(capsys, "base", GENSET, "--freq", "2:60:5", "--about", "0,0,0.5",
                          "--json"))
    api = vibiso.acceleration_transmissibility(genset, np.linspace(2, 60, 5),
                                               about=[0.0, 0.0, 0.5])
    assert data["type"] == "LoadResponse"
    assert data["inputs"] == [f"ground.{d}" for d in ("x", "y", "z", "rx", "ry", "rz")]
    assert np.array_equal(complex_values(data), api.values)
    # docs/excitation.md: at 30 Hz the genset feels 0.9 % of a vertical deck vibration
    table = run(capsys, "base", GENSET, "--freq", "30:30:1", "--output", "genset.z")
    expected = abs(genset_vertical(30.0)[0])
    assert float(table.splitlines()[2].split()[1]) == pytest.approx(expected, rel=1e-5)
    assert expected == pytest.approx(0.0091, abs=5e-5)


def test_given_base_motion_per_isolator(capsys, genset):
    motion = vibiso.BaseMotion(points={"L1": [0, 0, 1.0], "L4": [0.5, 0, 0, 0, 0, 0.1]})
    api = vibiso.base_motion_response(genset, np.linspace(5, 50, 4), motion)
    out = run(capsys, "base", GENSET, "--freq", "5:50:4", "--at", "L1:0,0,1", "--at",
              "L4:0.5,0,0,0,0,0.1", "--csv", "--output", "raft.rz", "--output", "L2.Fz")
    rows = list(csv.reader(io.StringIO(out)))
    body = np.array(rows[1:], dtype=float)
    assert rows[0] == ["frequency_hz", "raft.rz/base.re", "raft.rz/base.im", "L2.Fz/base.re",
                       "L2.Fz/base.im"]
    assert (body[:, 1] + 1j * body[:, 2]).tolist() == api.select("raft.rz", "base").tolist()
    assert (body[:, 3] + 1j * body[:, 4]).tolist() == api.select("L2.Fz", "base").tolist()
    table = run(capsys, "base", GENSET, "--freq", "5:50:4", "--acceleration", "0,0,1,0,0,0")
    assert "absolute acceleration" in table


def test_random_base_acceleration_is_docs_excitation_example(capsys, genset):
    """docs/excitation.md: white 0.01 (m/s^2)^2/Hz, 1 to 200 Hz: 1.0015 m/s^2 RMS, 0.828 mm."""
    argv = ["random", GENSET, "--freq", "1:200:4001", "--psd", "0.01", "--acceleration",
            "0,0,1,0,0,0"]
    table = run(capsys, *argv).splitlines()
    # the closed form of the vertical chain: the genset's absolute acceleration, and L1's
    # deflection along p (the raft's motion relative to the ground, zg = -a_g / w^2)
    acceleration = white_rms(lambda f: abs(genset_vertical(f)[0]) ** 2, 0.01, 1.0, 200.0)
    deflection = white_rms(lambda f: abs(genset_vertical(f)[1] - 1) ** 2
                           / (2 * np.pi * f) ** 4, 0.01, 1.0, 200.0)
    assert acceleration == pytest.approx(1.0015, abs=5e-5)
    assert deflection * 1e3 == pytest.approx(0.828, abs=5e-4)
    genset_z = next(line for line in table if line.split()[0] == "genset.z").split()
    assert float(genset_z[2]) == pytest.approx(acceleration, rel=2e-5)  # the 4001-point sum
    l1 = next(line for line in table if line.split()[0] == "L1").split()
    assert float(l1[1]) == pytest.approx(deflection, rel=2e-5)
    data = json.loads(run(capsys, *argv, "--json", "--output", "genset.z", "--output",
                          "L1.deflection.p"))
    api = vibiso.random_response(genset, np.linspace(1, 200, 4001), 0.01,
                                 vibiso.BaseMotion(acceleration=[0, 0, 1, 0, 0, 0]))
    assert data["type"] == "RandomResponse"
    assert data["outputs"] == ["genset.z", "L1.deflection.p"]
    rows = api.outputs.index("genset.z"), api.outputs.index("L1.deflection.p")
    assert data["rms"] == api.rms[list(rows)].tolist()
    np.testing.assert_allclose(data["rms"], [api.motion_rms("genset.z"),
                                             api.deflection_rms("L1")[0]], rtol=1e-12)
    assert data["acceleration_rms"]["genset.z"] == api.motion_rms("genset.z", "acceleration")
    assert np.array_equal(data["psd"], api.values[:, rows, 0])


def test_random_force_from_a_psd_file(tmp_path, capsys, genset):
    freq = np.geomspace(2, 100, 40)
    psd = 1e4 / (1 + (freq / 30) ** 2)
    table = tmp_path / "psd.csv"
    table.write_text("frequency_hz,psd\n" + "".join(f"{float(f)!r},{float(s)!r}\n"
                                                for f, s in zip(freq, psd)))
    out = run(capsys, "random", GENSET, "--psd-file", str(table), "--force",
              "genset:1.1,0,0.9:0,0,1", "--csv", "--output", "L1.Fz")
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0] == ["frequency_hz", "input_psd", "L1.Fz.psd"]
    body = np.array(rows[1:], dtype=float)
    api = vibiso.random_response(genset, freq, psd,
                                 vibiso.PointLoad("genset", [1.1, 0, 0.9], [0, 0, 1]))
    assert body[:, 0].tolist() == freq.tolist() and body[:, 1].tolist() == psd.tolist()
    assert body[:, 2].tolist() == api.values[:, api.outputs.index("L1.Fz"), 0].tolist()
    text = run(capsys, "random", GENSET, "--psd-file", str(table), "--force",
               "genset:1.1,0,0.9:0,0,1", "--output", "L1.Fz")
    assert float(text.splitlines()[1].split()[1]) == pytest.approx(
        api.transmitted_rms()[api.grounded.index("L1"), 2], rel=1e-5)


@pytest.mark.parametrize(("argv", "message"), [
    (["base", GENSET, "--freq", "0:10:3"], r"base motion needs frequencies > 0 Hz"),
    (["base", GENSET, "--freq", "1:10:3", "--acceleration", "0,0,1"],
     r"--acceleration: expected 6 finite numbers"),
    (["base", GENSET, "--freq", "1:10:3", "--acceleration", "0,0,1,0,0,0", "--at", "L1:0,0,1"],
     r"give --acceleration .* or --at .*, not both"),
    (["base", GENSET, "--freq", "1:10:3", "--at", "L1"], r"--at: expected ISOLATOR:AX,AY,AZ"),
    (["base", GENSET, "--freq", "1:10:3", "--at", "L1:0,0,1,0"],
     r"--at L1: expected 3 or 6 finite numbers"),
    (["base", GENSET, "--freq", "1:10:3", "--at", "U1:0,0,1"], r'"U1" is not a grounded isolator'),
    (["random", GENSET, "--freq", "1:10:3", "--acceleration", "0,0,1,0,0,0"],
     r"give the input PSD: --psd S"),
    (["random", GENSET, "--freq", "1:10:3", "--psd", "-1", "--acceleration", "0,0,1,0,0,0"],
     r"--psd: a PSD is >= 0"),
    (["random", GENSET, "--freq", "1:10:3", "--psd", "1"], r"give one random input"),
    (["random", GENSET, "--freq", "1:10:3", "--psd", "1", "--input", "genset.Fz",
      "--acceleration", "0,0,1,0,0,0"], r"give one random input"),
    (["random", GENSET, "--freq", "1:10:1", "--psd", "1", "--input", "genset.Fz"],
     r"at least two strictly increasing frequencies"),
    (["random", GENSET, "--psd-file", "x.csv", "--freq", "1:10:3", "--input", "genset.Fz"],
     r"--psd-file gives the grid and the PSD"),
    (["random", GENSET, "--psd-file", "no-such.csv", "--input", "genset.Fz"],
     r"no-such\.csv: cannot read the CSV file"),
])
def test_bad_options_are_one_message(capsys, argv, message):
    assert main(argv) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vibiso: error: ")
    assert re.search(message, lines[0]), lines[0]


@pytest.mark.parametrize(("text", "message"), [
    ("frequency_hz,psd\n1,1\n", r"at least two rows"),
    ("frequency_hz,psd\n1,1\n1,2\n", r"line 3, column frequency_hz: 1 Hz does not follow 1 Hz"),
    ("frequency_hz,psd\n1,1\n2,-2\n", r"line 3, column psd: -2 is negative"),
    ("frequency_hz,level\n1,1\n2,2\n", r"the columns must be frequency_hz, psd"),
])
def test_bad_psd_files_name_the_line(tmp_path, capsys, text, message):
    table = tmp_path / "psd.csv"
    table.write_text(text)
    assert main(["random", GENSET, "--psd-file", str(table), "--input", "genset.Fz"]) == 1
    err = capsys.readouterr().err
    assert "psd.csv" in err and re.search(message, err), err
