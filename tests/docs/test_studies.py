"""docs/studies.md: its numbers, computed here (the closed form, the sweep, the choice)."""

from __future__ import annotations

import math
from pathlib import Path

import vibiso
from vibiso.study import optimise, read_study, run_sweep

ROOT = Path(__file__).resolve().parents[2]
STUDIES = ROOT / "examples" / "studies"
TEXT = (ROOT / "docs" / "studies.md").read_text()


def test_the_documented_inclination_is_the_closed_form_and_the_optimum():
    b, h, k_p, k_r = 0.4, 0.3, 1e6, 2e5
    t = (b * (k_p - k_r) - math.sqrt(b ** 2 * (k_p - k_r) ** 2 - 4 * h * h * k_p * k_r)) / (
        2 * h * k_p)
    beta = math.degrees(math.atan(t))
    assert f"**{beta:.4f} degrees**" in TEXT
    model = vibiso.ParametrisedModel.read(STUDIES / "inclined_pairs.toml")
    result = optimise(model, read_study(STUDIES / "decouple.toml"))
    assert f"{result.parameters['beta']:.6f}" in TEXT
    assert f"{result.start.purity['machine.y']:.8f}" in TEXT


def test_the_documented_sweep_rows():
    model = vibiso.ParametrisedModel.read(STUDIES / "inclined_pairs.toml")
    result = run_sweep(model, read_study(STUDIES / "sweep.toml"))
    for k in (0, 3, 6):
        e = result.evaluations[k]
        assert f"{e.frequencies_hz[0]:.4f}" in TEXT
        assert f"{e.purity['machine.y']:.6f}" in TEXT
        assert f"{e.transmissibility['running speed']:.6g}" in TEXT


def test_the_documented_catalogue_choice():
    model = vibiso.ParametrisedModel.read(STUDIES / "inclined_pairs.toml")
    result = optimise(model, read_study(STUDIES / "catalogue.toml"))
    assert f"**{result.parts['mounts']}**" in TEXT
