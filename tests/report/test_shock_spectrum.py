"""The shock section's SRS figure: the excitation's spectrum, the modes marked."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import vibiso
from vibiso.analysis.shock.srs import shock_response_spectrum
from vibiso.model.pulses import Pulse, Record
from vibiso.model.shock import ShockCase

pytest.importorskip("jinja2")


def test_each_case_has_its_srs_with_the_modes_marked():
    from vibiso.report.shock import section

    base = vibiso.load("examples/paper_rafted.toml")
    pulse = Pulse("half-sine", 15, 0.011)
    t = np.r_[0.0, 0.001, 0.0015, np.linspace(0.002, 0.02, 200)]  # uneven: resampled
    record = Record(times_s=t, acceleration=100.0 * np.sin(60 * t) * np.exp(-t / 0.005))
    system = dataclasses.replace(base, shock=(ShockCase("drop", pulse, "z", end_s=0.3),
                                              ShockCase("measured", record, "y", end_s=0.3)))
    part = section(system, vibiso.Plan(system))
    figure = part.figures["shock-0-srs"]
    expected = shock_response_spectrum(pulse)
    curve, marks = figure["data"]
    np.testing.assert_allclose(curve["y"], expected.acceleration_g)
    np.testing.assert_allclose(curve["x"], expected.frequencies_hz)
    modes = vibiso.solve_modes(base).frequencies_hz
    np.testing.assert_allclose(marks["x"], modes[modes >= expected.frequencies_hz[0]])
    assert figure["layout"]["xaxis"]["type"] == "log"
    assert 'id="shock-0-srs"' in part.html and 'id="shock-1-srs"' in part.html
    measured = part.figures["shock-1-srs"]["data"][0]
    resampled = shock_response_spectrum(record.sample(record.time_step_s))
    np.testing.assert_allclose(measured["y"], resampled.acceleration_g)
