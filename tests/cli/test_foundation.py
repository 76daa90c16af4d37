"""`vibiso foundation` and `vibiso insertion-loss` on the shipped deck example, and a bad
``[foundation]`` failing every command, `vibiso modes` first."""

import csv
import io
import json
import re
from pathlib import Path

import numpy as np
import pytest

import vibiso
from vibiso.analysis.foundation import receptance_at
from vibiso.cli import main
from vibiso.io import load_foundation

ROOT = Path(__file__).resolve().parents[2]
DECK = ROOT / "examples" / "single_stage_on_deck.toml"
SINGLE = str(ROOT / "examples" / "paper_single_stage.toml")


@pytest.fixture(scope="module")
def deck():
    system = vibiso.load(DECK)
    return system, load_foundation(DECK, system)


def run(capsys, *argv: str) -> str:
    assert main(list(argv)) == 0
    return capsys.readouterr().out


def fails(capsys, *argv: str) -> str:
    assert main(list(argv)) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vibiso: error: ")
    return lines[0]


def test_the_deck_example_is_the_paper_machine_on_an_infinite_plate(deck):
    """The example's [foundation] is docs/foundation.md's deck built in Python."""
    system, foundation = deck
    paper = vibiso.load(SINGLE)
    assert (vibiso.solve_modes(system).frequencies_hz.tolist()
            == vibiso.solve_modes(paper).frequencies_hz.tolist())
    mounts = [iso.name for iso in paper.isolators if iso.grounded]
    built = vibiso.plate_foundation(
        mounts, thickness=0.020, youngs_modulus=210e9, density=7850.0,
        positions=[iso.point_b for iso in paper.isolators if iso.grounded], coupled=True)
    assert np.array_equal(receptance_at(foundation, [50.0]), receptance_at(built, [50.0]))


def test_foundation_power_is_docs_foundation_example(capsys, deck):
    """docs/foundation.md: [23.0, 0.48, 0.077] nW into the deck; the undamped mounts pass
    all the power the force puts in (input power = power into the deck)."""
    table = run(capsys, "foundation", str(DECK), "--input", "machine.Fz", "--freq",
                "25:100:4").splitlines()
    values = np.array([line.split()[1:] for line in table[2:]], dtype=float)
    for value, printed, digit in zip(values[[0, 1, 3], 1] * 1e9, [23.0, 0.48, 0.077],
                                     [0.05, 0.005, 0.0005]):  # to the digits docs print
        assert value == pytest.approx(printed, abs=digit)
    np.testing.assert_allclose(values[:, 0], values[:, 1], rtol=1e-5)
    system, foundation = deck
    freq = np.linspace(25, 100, 4)
    api = vibiso.foundation_response(system, foundation, freq, {"machine.Fz": 2.0})
    data = json.loads(run(capsys, "foundation", str(DECK), "--input", "machine.Fz=2",
                          "--freq", "25:100:4", "--json"))
    assert data["type"] == "FoundationResponse"
    assert data["points"] == list(api.points) and data["point_dofs"] == ["x", "y", "z"]
    assert data["total_power"] == api.total_power.tolist()
    assert data["input_power"] == api.input_power.tolist()
    assert np.array_equal(np.array(data["real"]) + 1j * np.array(data["imag"]), api.values)


def test_foundation_csv_and_selected_outputs(capsys, deck):
    system, foundation = deck
    api = vibiso.foundation_response(system, foundation, [40.0, 80.0], "machine.Fz")
    out = run(capsys, "foundation", str(DECK), "--input", "machine.Fz", "--freq", "40:80:2",
              "--csv", "--output", "I1.Fz", "--output", "I1.z")
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0] == ["frequency_hz", "input_power", "total_power", "I1.Fz/machine.Fz.re",
                       "I1.Fz/machine.Fz.im", "I1.z/machine.Fz.re", "I1.z/machine.Fz.im"]
    body = np.array(rows[1:], dtype=float)
    assert body[:, 2].tolist() == api.total_power.tolist()
    assert (body[:, 3] + 1j * body[:, 4]).tolist() == api.select("I1.Fz", "machine.Fz").tolist()


def test_insertion_loss_on_the_deck_and_on_a_rigid_foundation(capsys, deck):
    """docs/foundation.md: [-3.3, 4.3, 16.2] dB on the deck, [12.2, 25.7, 38.1] dB rigid."""
    argv = ["insertion-loss", str(DECK), "--input", "machine.Fz", "--freq", "25:100:4"]
    table = run(capsys, *argv).splitlines()
    np.testing.assert_allclose([float(table[n].split()[1]) for n in (2, 3, 5)],
                               [-3.3, 4.3, 16.2], atol=0.06)
    system, foundation = deck
    freq = np.linspace(25, 100, 4)
    data = json.loads(run(capsys, *argv, "--json", "--measure", "velocity"))
    api = vibiso.insertion_loss(system, foundation, freq, "machine.Fz", measure="velocity")
    assert data["type"] == "InsertionLoss" and data["measure"] == "velocity"
    assert data["values_db"] == api.values_db.tolist()
    rigid = run(capsys, *argv, "--rigid").splitlines()
    np.testing.assert_allclose([float(rigid[n].split()[1]) for n in (2, 3, 5)],
                               [12.2, 25.7, 38.1], atol=0.06)
    rows = list(csv.reader(io.StringIO(run(capsys, *argv, "--rigid", "--csv", "--measure",
                                           "Fz"))))
    api = vibiso.rigid_insertion_loss(system, freq, "machine.Fz", measure="Fz")
    assert rows[0] == ["frequency_hz", "insertion_loss_db", "reference", "isolated"]
    body = np.array(rows[1:], dtype=float)
    assert body[:, 1].tolist() == api.values_db.tolist()
    assert body[:, 2].tolist() == [1.0] * 4   # a bolted machine passes the whole 1 N


def test_rigid_insertion_loss_of_a_load_without_that_resultant(capsys):
    """A vertical force at the CoG has no resultant Mx about it: the message says why."""
    message = fails(capsys, "insertion-loss", SINGLE, "--input", "machine.Fz", "--freq",
                    "25:100:4", "--rigid", "--measure", "Mx")
    assert "the load has no resultant Mx" in message


def test_rigid_insertion_loss_moment_matches_the_api(capsys):
    system = vibiso.load(SINGLE)
    freq = np.linspace(25, 100, 4)
    data = json.loads(run(capsys, "insertion-loss", SINGLE, "--input", "machine.Fz",
                          "--freq", "25:100:4", "--rigid", "--measure", "My", "--about",
                          "0.5,0,0", "--json"))
    api = vibiso.rigid_insertion_loss(system, freq, "machine.Fz", measure="My",
                                      about=[0.5, 0.0, 0.0])
    assert data["values_db"] == api.values_db.tolist() and data["measure"] == "My"


@pytest.mark.parametrize(("argv", "message"), [
    (["foundation", SINGLE, "--input", "machine.Fz", "--freq", "1:2:2"],
     r"paper_single_stage\.toml: the model file has no \[foundation\] table .* "
     r"vibiso insertion-loss --rigid"),
    (["insertion-loss", SINGLE, "--input", "machine.Fz", "--freq", "1:2:2"],
     r"has no \[foundation\] table"),
    (["insertion-loss", str(DECK), "--input", "machine.Fz", "--freq", "1:2:2", "--measure",
      "moment"], r"--measure moment: on the flexible foundation compare one of power, "
     r"velocity, force \(with --rigid: force, moment"),
    (["insertion-loss", str(DECK), "--input", "machine.Fz", "--freq", "1:2:2", "--rigid",
      "--measure", "power"], r"--measure power: on a rigid foundation compare one of force"),
    (["insertion-loss", str(DECK), "--input", "machine.Fz", "--freq", "1:2:2", "--about",
      "0,0,0"], r"--about goes with --rigid"),
    (["insertion-loss", str(DECK), "--input", "machine.Fz", "--freq", "1:2:2", "--rigid",
      "--body", "machine"], r"--body goes with the flexible foundation"),
    (["insertion-loss", str(DECK), "--input", "machine.Fz", "--freq", "1:2:2", "--body",
      "raft"], r'unknown body "raft"'),
    (["foundation", str(DECK), "--input", "machine.Fz", "--freq", "1:2:2", "--output",
      "I7.Fz"], r'unknown output "I7\.Fz"'),
])
def test_bad_options_are_one_message(capsys, argv, message):
    assert re.search(message, fails(capsys, *argv))


def _with_foundation(tmp_path, table: str) -> str:
    model = tmp_path / "model.toml"
    model.write_text(Path(SINGLE).read_text() + "\n[foundation]\n" + table)
    return str(model)


@pytest.mark.parametrize(("table", "message"), [
    ('type = "plate"\nthickness = 0.02\n',
     r'model\.toml: foundation\.type: unknown type "plate"; use one of springs, '
     r"infinite_plate, csv, uff"),
    ('type = "infinite_plate"\nthickness = 0.02\ndensity = 7850.0\n',
     r'foundation\.youngs_modulus: missing required key for type = "infinite_plate"'),
    ('type = "springs"\nstiffness = [1e7, 1e7, 1e7]\nthickness = 0.02\n',
     r'foundation\.thickness: not a key of type = "springs"'),
    ('type = "springs"\nstiffness = [1e7, 1e7]\n', r"foundation\.stiffness"),
    ('type = "csv"\nfile = "missing.csv"\n', r"missing\.csv: cannot read"),
    ('type = "springs"\nstifness = [1e7, 1e7, 1e7]\n',
     r'foundation\.stifness: unknown key \(did you mean "stiffness"\?\)'),
])
@pytest.mark.parametrize("command", [["modes"], ["static"], ["transmitted", "--input",
                                                             "machine.Fz", "--freq", "1:2:2"]])
def test_a_bad_foundation_fails_every_command_clearly(tmp_path, capsys, table, message,
                                                      command):
    """Done when: a model file with a bad [foundation] fails `vibiso modes` with a clear
    message; the model and its mounts are fine, but the file is not."""
    model = _with_foundation(tmp_path, table)
    line = fails(capsys, command[0], model, *command[1:])
    assert "model.toml" in line and re.search(message, line), line


@pytest.mark.parametrize(("table", "message"), [
    ('type = "springs"\nstiffness = [1e7, 1e7, 1e7]\npoints = ["I1", "I9"]\n',
     r'foundation\.points: the foundation has 2 points and the model 6 grounded isolators; '
     r'without positions each point is named after one grounded isolator \(unknown: "I9"'),
    ('type = "springs"\nstiffness = [1e7, 1e7, 1e7]\npositions = { P1 = [0, 0, 0] }\n',
     r'foundation\.positions: isolator "I1" stands at .* which is no point of the foundation'),
])
def test_foundation_points_that_do_not_match_the_isolators(tmp_path, capsys, table, message):
    """Points that match no grounded isolator are found when the foundation meets the model
    (vibiso.load checks the table itself, not yet its points against the isolators)."""
    model = _with_foundation(tmp_path, table)
    line = fails(capsys, "foundation", model, "--input", "machine.Fz", "--freq", "1:2:2")
    assert "model.toml" in line and re.search(message, line), line


# --- the report's section for a [foundation] ------------------------------------------

def test_the_report_section_draws_the_apis_numbers(deck):
    from vibiso.report.foundation import _grid, section

    system, foundation = deck
    part = section(system, vibiso.Plan(system))
    assert part.id == "foundation" and part.title == "Flexible foundation"
    freq = _grid(system, foundation, vibiso.Plan(system))
    power = part.figures["foundation-power"]["data"][0]
    assert power["x"] == freq.tolist()
    assert power["y"] == vibiso.foundation_response(system, foundation, freq,
                                                    "machine.Fz").total_power.tolist()
    flexible, rigid = part.figures["foundation-loss"]["data"]
    assert flexible["y"] == vibiso.insertion_loss(system, foundation, freq,
                                                  "machine.Fz").values_db.tolist()
    assert rigid["y"] == vibiso.rigid_insertion_loss(system, freq, "machine.Fz").values_db.tolist()
    # the table: the insertion loss at the 25 Hz forcing, computed there (docs/foundation.md)
    assert "-3.3 dB / 12.2 dB" in part.html and "running speed, vertical" in part.html


def test_the_section_is_only_for_a_model_file_with_a_foundation(deck, tmp_path):
    from dataclasses import replace

    from vibiso.report.foundation import section

    system, _ = deck
    single = vibiso.load(SINGLE)
    assert section(single, vibiso.Plan(single)) is None
    bare = replace(system, foundation=None)
    assert section(bare, vibiso.Plan(bare)) is None   # a System without one
    lossless = _with_foundation(tmp_path, 'type = "springs"\nstiffness = [1e8, 1e8, 1e8]\n')
    lossless_system = vibiso.load(lossless)
    part = section(lossless_system, vibiso.Plan(lossless_system))
    assert "absorbs no power under machine.Fz" in part.html
    assert "(velocity)" in part.figures["foundation-loss"]["data"][0]["name"]


def test_the_report_page_has_the_foundation_section(tmp_path):
    pytest.importorskip("jinja2")
    pytest.importorskip("plotly")
    from vibiso.report import write_report

    out = write_report(vibiso.load(DECK), tmp_path / "deck.html", source=DECK)
    page = out.read_text()
    assert '<section id="foundation">' in page and '<a href="#foundation">' in page
    assert 'id="foundation-power"' in page and 'id="foundation-loss"' in page


def test_the_loaded_system_holds_the_model_files_foundation(deck):
    """vibiso.load builds [foundation] into System.foundation: the same points as
    load_foundation; a System without one, or a changed copy, holds None or what it got."""
    import dataclasses

    from vibiso.errors import ModelError

    system, foundation = deck
    assert system.foundation.points == foundation.points
    np.testing.assert_array_equal(receptance_at(system.foundation, [50.0]),
                                  receptance_at(foundation, [50.0]))
    assert vibiso.load(ROOT / "examples" / "paper_single_stage.toml").foundation is None
    assert dataclasses.replace(system, foundation=None).foundation is None
    with pytest.raises(ModelError, match="foundation"):
        dataclasses.replace(system, foundation="deck")
