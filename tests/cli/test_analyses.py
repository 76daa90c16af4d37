"""`vibiso modes`, `frf`, `transmitted`, `static` and `forcing`: --json and --csv through the
one writer of io/results, the new options, and the text tables' display fixes."""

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
EXAMPLES = ROOT / "examples"
TWO_STAGE = str(EXAMPLES / "paper_two_stage.toml")
RAFTED = str(EXAMPLES / "paper_rafted.toml")
GENSET = str(EXAMPLES / "genset_on_raft.toml")
SINGLE = str(EXAMPLES / "paper_single_stage.toml")


def run(capsys, *argv: str) -> str:
    assert main(list(argv)) == 0
    return capsys.readouterr().out


def rows_of(text: str) -> tuple[list[str], list[list[str]]]:
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], rows[1:]


def fails(capsys, *argv: str) -> str:
    assert main(list(argv)) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vibiso: error: ")
    return lines[0]


# --- modes ----------------------------------------------------------------------------

def test_modes_json_keeps_its_keys_and_adds_type_and_method(capsys):
    data = json.loads(run(capsys, "modes", RAFTED, "--json"))
    modes = vibiso.solve_modes(vibiso.load(RAFTED))
    assert data["type"] == "Modes" and data["method"] == modes.method
    assert data["frequencies_hz"] == modes.frequencies_hz.tolist()   # to the last digit
    assert np.array_equal(data["shapes"], modes.shapes)
    assert np.array_equal(data["kinetic_energy"], modes.kinetic_energy)
    assert data["dominant_dofs"][0] == [list(pair) for pair in modes.dominant_dofs(0)]


def test_modes_csv_one_row_per_mode_with_its_shape(capsys):
    header, body = rows_of(run(capsys, "modes", TWO_STAGE, "--csv"))
    modes = vibiso.solve_modes(vibiso.load(TWO_STAGE))
    assert header[:3] == ["mode", "frequency_hz", "description"]
    assert len(body) == len(modes) == 42
    assert [float(row[1]) for row in body] == modes.frequencies_hz.tolist()
    column = header.index("shape.machine.z")
    assert [float(row[column]) for row in body] == modes.shapes[2].tolist()
    assert body[0][2] == modes.descriptions[0]


def test_effective_masses_sum_to_the_total_mass(capsys):
    """Over all modes of a model without rigid-body modes the effective masses of each
    translation sum to the total mass (the mass-normalised modes are complete)."""
    data = json.loads(run(capsys, "modes", TWO_STAGE, "--effective-mass", "--json"))
    system = vibiso.load(TWO_STAGE)
    assert data["type"] == "EffectiveMass" and data["directions"][:3] == ["x", "y", "z"]
    masses = np.array(data["masses"])
    assert masses.shape == (6, 42)
    np.testing.assert_allclose(masses[:3].sum(axis=1), system.total_mass, rtol=1e-10)
    api = vibiso.effective_mass(system, vibiso.solve_modes(system))
    assert np.array_equal(masses, api.masses)
    header, body = rows_of(run(capsys, "modes", TWO_STAGE, "--effective-mass", "--csv",
                               "--about", "0,0,1"))
    about = vibiso.effective_mass(system, vibiso.solve_modes(system), about=np.array([0.0, 0.0,
                                                                                      1.0]))
    assert header[:7] == ["mode", "x", "y", "z", "rx", "ry", "rz"]
    assert [float(row[4]) for row in body] == about.masses[3].tolist()
    table = run(capsys, "modes", TWO_STAGE, "--effective-mass")
    # mode 3 of Table 6 is the vertical bounce: nearly all of the z mass
    third = table.splitlines()[4].split()
    assert third[0] == "3" and float(third[4]) == pytest.approx(
        100 * api.mass_fractions[2, 2], abs=0.05)


def test_modes_table_keeps_the_descriptions_in_one_column(tmp_path, capsys):
    """Long dominant-DOF entries (long body names) used to push the description out of line."""
    model = tmp_path / "long.toml"
    model.write_text("""
[[bodies]]
name = "a_machine_with_a_rather_long_name"
mass = 100.0
inertia = [10.0, 10.0, 10.0]
cog = [0.0, 0.0, 1.0]
[[bodies]]
name = "the_raft_underneath_with_long_name"
mass = 100.0
inertia = [10.0, 10.0, 10.0]
[[isolators]]
name = "U"
body_a = "a_machine_with_a_rather_long_name"
point_a = [0.0, 0.0, 0.5]
body_b = "the_raft_underneath_with_long_name"
stiffness = [1e5, 1e5, 1e5, 1e4, 1e4, 1e4]
[[isolators]]
name = "L"
body_a = "the_raft_underneath_with_long_name"
point_a = [0.0, 0.0, -0.1]
stiffness = [1.3e5, 1.1e5, 1.2e5, 2e4, 2.1e4, 2.2e4]
""")
    lines = run(capsys, "modes", str(model)).splitlines()
    start = lines[0].index("description")
    modes = vibiso.solve_modes(vibiso.load(model))
    assert max(len(", ".join(f"{label} {100 * s:.0f}%" for label, s in modes.dominant_dofs(k)[:3]))
               for k in range(len(modes))) > 44   # the old fixed width
    for k, line in enumerate(lines[1:]):
        assert line[start:] == modes.descriptions[k]
        assert line[start - 2:start] == "  "


# --- frf and transmitted --------------------------------------------------------------

def test_frf_json_is_the_generic_harmonic_schema(capsys):
    data = json.loads(run(capsys, "frf", TWO_STAGE, "--input", "machine.Fz", "--output",
                          "machine.z", "--output", "machine.rx", "--freq", "1:50:6",
                          "--kind", "accelerance", "--json"))
    api = vibiso.frf(vibiso.load(TWO_STAGE), np.linspace(1, 50, 6), ["machine.Fz"],
                     ["machine.z", "machine.rx"], kind="accelerance")
    assert data["type"] == "FrequencyResponse" and data["kind"] == "accelerance"
    assert data["method"] == api.method
    assert data["outputs"] == ["machine.z", "machine.rx"] and data["inputs"] == ["machine.Fz"]
    assert np.array_equal(np.array(data["real"]) + 1j * np.array(data["imag"]), api.values)


def test_transmitted_load_case_with_amplitudes(capsys):
    data = json.loads(run(capsys, "transmitted", SINGLE, "--input", "machine.Fz=250",
                          "--input", "machine.Mx=-40.5", "--freq", "2:80:5", "--json"))
    api = vibiso.transmitted_forces(vibiso.load(SINGLE), np.linspace(2, 80, 5),
                                    {"machine.Fz": 250.0, "machine.Mx": -40.5})
    assert data["type"] == "TransmittedForces"
    assert data["excitation"] == {"machine.Fz": [250.0, 0.0], "machine.Mx": [-40.5, 0.0]}
    assert np.array_equal(np.array(data["real"]) + 1j * np.array(data["imag"]), api.values)
    assert data["summed_magnitude"]["Fz"] == api.summed_magnitude("Fz").tolist()


def test_transmitted_summary_balances_a_static_load(capsys):
    """At 0 Hz the foundation takes the whole load: the resultant is the applied 1 N."""
    data = json.loads(run(capsys, "transmitted", RAFTED, "--input", "machine.Fz", "--freq",
                          "0:30:4", "--summary", "--about", "0.1,0,0", "--json"))
    assert data["type"] == "TransmittedSummary" and data["about"] == [0.1, 0.0, 0.0]
    resultant = np.array(data["resultant"]["real"]) + 1j * np.array(data["resultant"]["imag"])
    # the load at the CoG on x = 0: its moment about x = 0.1 is (-0.1, 0, z) x (0, 0, 1)
    np.testing.assert_allclose(resultant[0], [0, 0, 1, 0, 0.1, 0], atol=1e-9)
    api = vibiso.transmitted_summary(vibiso.load(RAFTED), np.linspace(0, 30, 4), "machine.Fz",
                                     about=[0.1, 0.0, 0.0])
    assert np.array_equal(resultant, api.resultant)
    assert data["summed_magnitude"] == api.summed_magnitude.tolist()
    header, body = rows_of(run(capsys, "transmitted", RAFTED, "--input", "machine.Fz",
                               "--freq", "0:30:4", "--summary", "--csv"))
    assert header[:7] == ["frequency_hz", *(f"sum|{c}|" for c in
                                            ("Fx", "Fy", "Fz", "Mx", "My", "Mz"))]
    column = header.index("resultant.Fz.re")
    assert float(body[0][column]) == pytest.approx(1.0, rel=1e-9)
    table = run(capsys, "transmitted", RAFTED, "--input", "machine.Fz", "--freq", "0:0:1",
                "--summary").splitlines()
    assert "|R.Fz|" in table[1] and float(table[2].split()[9]) == pytest.approx(1.0, rel=1e-9)


# --- static and forcing ----------------------------------------------------------------

def test_static_table_shows_round_off_as_zero(capsys):
    """The genset's mounts are vertical and symmetric about both CoGs: under gravity no
    mount carries a lateral force (exactly), which the solve gives as round-off."""
    system = vibiso.load(GENSET)
    gravity = vibiso.solve_static(system)[0]
    lateral = np.array([iso.forces[1:3] for iso in gravity.isolators])
    assert np.all(np.abs(lateral) < 1e-6)
    out = run(capsys, "static", GENSET)
    assert not re.search(r"e-\d\d", out)
    first = out.splitlines()[2].split()
    assert first[0] == "U1" and first[2:4] == ["0", "0"]
    assert float(first[1]) == pytest.approx(3000 * 9.81 / 6, rel=1e-10)


def test_static_clean_is_relative_to_the_largest_force():
    gravity = vibiso.solve_static(vibiso.load(GENSET))[0]
    largest = max(np.abs(iso.forces).max() for iso in gravity.isolators)
    values = np.array([0.5e-9 * largest, 2e-9 * largest, -largest])
    assert gravity.clean(values).tolist() == [0.0, values[1], values[2]]


def test_static_json_and_csv_match_the_api(capsys):
    results = vibiso.solve_static(vibiso.load(GENSET))
    data = json.loads(run(capsys, "static", GENSET, "--json"))
    assert data["type"] == "StaticResult" and len(data["cases"]) == len(results)
    case = data["cases"][1]
    assert case["name"] == results[1].case and case["method"] == results[1].method
    assert case["isolators"][0]["forces"]["Fp"] == results[1].isolators[0].forces[0]
    header, body = rows_of(run(capsys, "static", GENSET, "--csv"))
    assert header[:4] == ["case", "isolator", "axial_load", "Fp"]
    assert len(body) == len(results) * 10
    row = body[10 + 6]   # the second case, L1
    iso = results[1].isolators[6]
    assert row[:2] == [results[1].case, "L1"]
    assert [float(v) for v in row[3:9]] == iso.forces.tolist()
    assert [float(v) for v in row[9:15]] == iso.deflection.tolist()


def test_forcing_csv_matches_the_api(capsys):
    checks = vibiso.check_forcing(vibiso.load(GENSET))
    header, body = rows_of(run(capsys, "forcing", GENSET, "--csv"))
    assert header[:2] == ["name", "frequency_hz"] and len(body) == len(checks)
    for row, check in zip(body, checks):
        assert row[0] == check.forcing.name
        assert float(row[header.index("isolation_db")]) == check.isolation_db
        assert row[header.index("nearest_modes")] == ";".join(str(k + 1)
                                                              for k, _, _ in check.nearest)
    assert body[3][header.index("warnings")]   # the idle order is near a raft mode
    data = json.loads(run(capsys, "forcing", GENSET, "--json"))
    assert data["type"] == "ForcingCheck"
    assert data["forcing"][0]["transmitted"] == checks[0].transmitted


def test_forcing_without_entries_writes_an_empty_list(capsys):
    assert json.loads(run(capsys, "forcing", TWO_STAGE, "--json"))["forcing"] == []
    assert rows_of(run(capsys, "forcing", TWO_STAGE, "--csv"))[1] == []


@pytest.mark.parametrize(("argv", "message"), [
    (["modes", TWO_STAGE, "--effective-mass", "--about", "1,2"],
     r'--about: expected 3 finite numbers separated by commas \(e\.g\. 0,0,0\.5\), got "1,2"'),
    (["transmitted", TWO_STAGE, "--input", "machine.Fz", "--freq", "1:2:2", "--about", "0,0,0"],
     r"--about goes with --summary"),
    (["transmitted", TWO_STAGE, "--input", "machine.Fz=big", "--freq", "1:2:2"],
     r'--input: expected LOAD or LOAD=AMPLITUDE \(e\.g\. machine\.Fz=250\), got "machine\.Fz=big"'),
    (["transmitted", TWO_STAGE, "--input", "machine.Fz=nan", "--freq", "1:2:2"],
     r"--input: expected LOAD or LOAD=AMPLITUDE"),
])
def test_bad_options_are_one_message(capsys, argv, message):
    assert re.search(message, fails(capsys, *argv))


def test_json_and_csv_exclude_each_other(capsys):
    with pytest.raises(SystemExit):
        main(["static", GENSET, "--json", "--csv"])
    assert "not allowed with argument" in capsys.readouterr().err
