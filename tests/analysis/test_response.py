"""analysis/response.py: the multi-input transmitted_summary."""

import numpy as np
import pytest

import vibiso
from vibiso.errors import AnalysisError

FREQ = np.geomspace(1.0, 300.0, 41)


def test_several_inputs_give_what_each_gives_alone(rafted):
    """One solve of several inputs (labels and a load case) gives, for each, what it gives
    alone: the same forces reduced (transmitted_forces) to rounding."""
    inputs = ["machine.Fz", "raft.Mx", {"machine.Fx": 1.0, "machine.My": 0.5j}]
    summaries = vibiso.transmitted_summary(rafted, FREQ, inputs, about=[0.1, 0.0, -1.0],
                                           chunk=7)
    assert isinstance(summaries, tuple) and len(summaries) == 3
    for case, summary in zip(inputs, summaries):
        full = vibiso.transmitted_forces(rafted, FREQ, case)
        scale = np.abs(full.values).max()
        for n, name in enumerate(full.components):
            np.testing.assert_allclose(summary.summed_magnitude[:, n],
                                       full.summed_magnitude(name), rtol=1e-12,
                                       atol=1e-12 * scale)
        np.testing.assert_allclose(summary.resultant, full.resultant([0.1, 0.0, -1.0]),
                                   rtol=1e-12, atol=1e-12 * np.abs(summary.resultant).max())
        assert summary.isolators == full.isolators and summary.method == full.method
        np.testing.assert_array_equal(summary.about, [0.1, 0.0, -1.0])


def test_one_input_is_one_summary(rafted):
    alone = vibiso.transmitted_summary(rafted, FREQ, "machine.Fz")
    (listed,) = vibiso.transmitted_summary(rafted, FREQ, ["machine.Fz"])
    assert isinstance(alone, vibiso.TransmittedSummary)
    np.testing.assert_array_equal(alone.summed_magnitude, listed.summed_magnitude)
    np.testing.assert_array_equal(alone.resultant, listed.resultant)


def test_no_input_and_an_unknown_input_are_refused(rafted):
    with pytest.raises(AnalysisError, match="give at least one input"):
        vibiso.transmitted_summary(rafted, FREQ, [])
    with pytest.raises(AnalysisError, match=r'unknown input "machine\.Fw"'):
        vibiso.transmitted_summary(rafted, FREQ, ["machine.Fz", "machine.Fw"])


def test_frf_and_transmitted_summary_is_the_two_from_one_solve(rafted):
    """The report's response step: the FRFs are frf's and the summaries transmitted_summary's
    (to rounding: the loads are solved together)."""
    from vibiso.analysis.response import frf_and_transmitted_summary

    inputs, outputs = ["machine.Fz", "raft.Mx"], ["machine.z", "raft.rx", "raft.y"]
    response, summaries = frf_and_transmitted_summary(rafted, FREQ, inputs, outputs, chunk=9)
    api = vibiso.frf(rafted, FREQ, inputs, outputs)
    assert response.inputs == api.inputs and response.outputs == api.outputs
    assert response.kind == "receptance" and response.method == api.method
    np.testing.assert_allclose(response.values, api.values, rtol=1e-12,
                               atol=1e-12 * np.abs(api.values).max())
    for label, summary in zip(inputs, summaries):
        alone = vibiso.transmitted_summary(rafted, FREQ, label)
        np.testing.assert_allclose(summary.summed_magnitude, alone.summed_magnitude,
                                   rtol=1e-12, atol=1e-12 * alone.summed_magnitude.max())
        assert summary.isolators == alone.isolators
