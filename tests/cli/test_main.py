"""The vibiso command: what it prints matches the API, and bad input fails cleanly."""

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
TWO_STAGE = str(ROOT / "examples" / "paper_two_stage.toml")
RAFTED = str(ROOT / "examples" / "paper_rafted.toml")


def test_readme_first_command_prints_table6(capsys):
    """The README's first command ends in `vibiso modes examples/paper_two_stage.toml`."""
    readme = (ROOT / "README.md").read_text()
    assert "vibiso modes examples/paper_two_stage.toml" in readme.split("```sh")[1]
    assert main(["modes", TWO_STAGE]) == 0
    out = capsys.readouterr().out
    rows = [line.split() for line in out.splitlines()[1:]]
    assert [row[1] for row in rows[:6]] == ["3.46", "4.93", "7.55", "9.96", "10.90", "10.97"]
    assert "x translation of machine" in out
    assert len(rows) == 42


def test_readme_test_command_is_what_ci_runs():
    readme = (ROOT / "README.md").read_text()
    test_command = readme.split("```sh")[2].split("```")[0].strip()
    assert test_command in (ROOT / ".ci" / "run").read_text()


def test_modes_json(capsys):
    assert main(["modes", RAFTED, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    modes = vibiso.solve_modes(vibiso.load(RAFTED))
    assert data["frequencies_hz"] == pytest.approx(modes.frequencies_hz.tolist(), rel=1e-15)
    assert data["dof_labels"] == list(modes.dof_labels)
    assert data["descriptions"] == list(modes.descriptions)


def test_frf_csv_matches_api(capsys):
    assert main(["frf", TWO_STAGE, "--input", "machine.Fz", "--input", "machine.Mx",
                 "--output", "machine.z", "--freq", "1:100:7", "--log", "--csv",
                 "--kind", "mobility"]) == 0
    rows = list(csv.reader(io.StringIO(capsys.readouterr().out)))
    header, body = rows[0], np.array(rows[1:], dtype=float)
    f = np.geomspace(1, 100, 7)
    np.testing.assert_allclose(body[:, 0], f, rtol=1e-15)
    expected = vibiso.frf(vibiso.load(TWO_STAGE), f, ["machine.Fz", "machine.Mx"], ["machine.z"],
                                          kind="mobility").values[:, 0, 1]
    column = header.index("machine.z/machine.Mx.re")
    np.testing.assert_allclose(body[:, column] + 1j * body[:, column + 1], expected, rtol=1e-15)


def test_frf_json_and_table(capsys):
    assert main(["frf", RAFTED, "--input", "machine.Fz", "--output", "raft.z",
                 "--freq", "0:20:5", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert np.shape(data["real"]) == (5, 1, 1)
    assert data["frequencies_hz"] == [0.0, 5.0, 10.0, 15.0, 20.0]
    assert main(["frf", RAFTED, "--input", "machine.Fz", "--output", "raft.z",
                 "--freq", "0:20:5"]) == 0
    assert "raft.z/machine.Fz" in capsys.readouterr().out


def test_transmitted_json_matches_api(capsys):
    assert main(["transmitted", TWO_STAGE, "--input", "machine.Fz", "--freq", "1:300:4",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    api = vibiso.transmitted_forces(vibiso.load(TWO_STAGE), np.linspace(1, 300, 4), "machine.Fz")
    assert data["isolators"] == list(api.isolators)
    np.testing.assert_allclose(data["summed_magnitude"]["Fz"], api.summed_magnitude("Fz"),
                               rtol=1e-15)
    np.testing.assert_allclose(np.array(data["real"]) + 1j * np.array(data["imag"]),
                               api.values, rtol=1e-15)


def test_transmitted_table_and_csv(capsys):
    assert main(["transmitted", RAFTED, "--input", "machine.Fz", "--freq", "0:0:1"]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1].split()
    assert float(last[3]) == pytest.approx(1.0, rel=1e-5)   # sum|Fz| at 0 Hz: the 1 N load
    assert main(["transmitted", RAFTED, "--input", "machine.Fz", "--freq", "1:2:2",
                 "--csv"]) == 0
    rows = list(csv.reader(io.StringIO(capsys.readouterr().out)))
    assert rows[0][:4] == ["frequency_hz", "sum|Fx|", "sum|Fy|", "sum|Fz|"]
    assert len(rows) == 3 and len(rows[1]) == 1 + 6 + 6 * 6 * 2


@pytest.mark.parametrize(("argv", "message"), [
    (["modes", "no-such-file.toml"], r"no-such-file\.toml: cannot read the model file"),
    (["frf", TWO_STAGE, "--input", "machine.Fq", "--output", "machine.z", "--freq", "1:2:2"],
     r'unknown input "machine\.Fq" \(did you mean "machine\.Fz"\?\)'),
    (["frf", TWO_STAGE, "--input", "machine.Fz", "--output", "machine.zz", "--freq", "1:2:2"],
     r'unknown output "machine\.zz"'),
    (["transmitted", TWO_STAGE, "--input", "machine.Fz", "--freq", "1:2"],
     r"--freq: expected START:STOP:N"),
    (["transmitted", TWO_STAGE, "--input", "machine.Fz", "--freq", "0:2:3", "--log"],
     r"START must be > 0"),
])
def test_bad_input_is_one_message_and_exit_1(capsys, argv, message):
    assert main(argv) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vibiso: error: ")
    assert re.search(message, lines[0])


def test_rigid_body_modes_warn_on_stderr(tmp_path, capsys):
    model = tmp_path / "free.toml"
    model.write_text('[[bodies]]\nname = "m"\nmass = 1.0\ninertia = [1.0, 1.0, 1.0]\n')
    assert main(["modes", str(model)]) == 0
    captured = capsys.readouterr()
    assert "vibiso: warning: 6 rigid-body (zero-frequency) mode(s)" in captured.err
    assert len(captured.out.splitlines()) == 7


def test_report_command_writes_one_html_file_quietly(tmp_path, capsys):
    out = tmp_path / "r.html"
    assert main(["report", str(ROOT / "examples" / "paper_single_stage.toml"), "-o",
                 str(out)]) == 0
    assert capsys.readouterr() == ("", "")  # no progress bar when stderr is not a terminal
    text = out.read_text()
    assert text.startswith("<!DOCTYPE html>") and "paper_single_stage.toml" in text


def test_report_command_wants_an_html_name(tmp_path, capsys):
    assert main(["report", TWO_STAGE, "-o", str(tmp_path / "r.pdf")]) == 1
    assert "-o: the report is an HTML file" in capsys.readouterr().err


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_bar_only_on_a_terminal_and_after_a_second(monkeypatch):
    from vibiso import cli

    monkeypatch.setattr("sys.stderr", io.StringIO())
    with cli.common.progress(3, "x") as bar:
        assert bar.disable
    monkeypatch.setattr("sys.stderr", _Terminal())
    with cli.common.progress(3, "x") as bar:
        assert not bar.disable and bar.delay == 1.0


def test_sweeps_in_chunks_give_the_same_numbers(monkeypatch, capsys):
    from vibiso import cli

    monkeypatch.setattr(cli.common, "SWEEP_CHUNK", 3)
    assert main(["transmitted", TWO_STAGE, "--input", "machine.Fz", "--freq", "1:300:8",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    api = vibiso.transmitted_forces(vibiso.load(TWO_STAGE), np.linspace(1, 300, 8), "machine.Fz")
    np.testing.assert_array_equal(np.array(data["real"]) + 1j * np.array(data["imag"]),
                                  api.values)
