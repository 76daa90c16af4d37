"""`vibiso spectrum-check`: the response-spectrum check's numbers reach the CLI unchanged,
and its options agree with the analysis."""

import json
from pathlib import Path

import numpy as np

import vibiso
from vibiso.cli import main
from vibiso.cli.spectrum_check import COMBINATIONS

ROOT = Path(__file__).resolve().parents[2]
MODEL = str(ROOT / "examples" / "paper_rafted.toml")
SPECTRA = str(ROOT / "examples" / "shock_spectrum_illustrative.csv")


def test_combinations_are_the_analysis_combinations():
    from vibiso.analysis.shock.spectrum import COMBINATIONS as ANALYSIS

    assert COMBINATIONS == ANALYSIS


def test_json_is_the_api(capsys):
    assert main(["spectrum-check", MODEL, "--spectrum", SPECTRA, "--combination", "cqc",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    api = vibiso.response_spectrum_check(vibiso.load(MODEL), vibiso.read_design_spectra(SPECTRA),
                                         combination="cqc")
    assert data["directions"] == list(api.directions) and data["combination"] == "cqc"
    np.testing.assert_array_equal(data["deflections"], api.deflections)
    np.testing.assert_array_equal(data["body_accelerations_g"], api.body_accelerations_g)


def test_table_shows_round_off_as_zero(capsys):
    """The rafted model is symmetric: a z shock deflects no mount along q (round-off only)."""
    assert main(["spectrum-check", MODEL, "--spectrum", SPECTRA]) == 0
    out = capsys.readouterr().out
    assert "e-13" not in out and "no clearance exceeded" in out


def test_a_missing_spectrum_file_is_named(capsys, tmp_path):
    assert main(["spectrum-check", MODEL, "--spectrum", str(tmp_path / "none.csv")]) == 1
    assert "none.csv" in capsys.readouterr().err
