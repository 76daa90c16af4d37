"""The one dispatch, vibiso.engine.solvers.solve, with loads that change with frequency.

Each path is checked against the direct solve, and the direct solve of a
frequency-dependent load against solving each frequency alone with its own
constant load (a second, independent route through the same equations).
"""

import dataclasses

import numpy as np
import pytest
import scipy.sparse
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

import vibiso
from tests.strategies import off_resonance_frequencies, systems
from vibiso.engine import solvers
from vibiso.model.frequency_table import FrequencyTable

RTOL = 1e-9
PROPERTY = settings(max_examples=15, deadline=None,
                    phases=[Phase.explicit, Phase.reuse, Phase.generate])


def _close(actual, desired):
    """Norm-wise relative error at each frequency."""
    axes = tuple(range(1, desired.ndim))
    error = np.abs(actual - desired).max(axis=axes)
    scale = np.abs(desired).max(axis=axes)
    assert np.all(error <= RTOL * scale), (error / scale).max()


def _random_loads(rng, nfreq, ndof, nl, inner=()):
    loads = rng.normal(size=(nfreq, ndof, nl)) + 1j * rng.normal(size=(nfreq, ndof, nl))
    for n in inner:
        loads[:, 6 * n:6 * n + 6] = 0.0
    return loads


def _check_all_paths(system, freq, rng):
    ndof = system.ndof
    observe = rng.normal(size=(5, ndof))
    inner = [n for n, b in enumerate(system.bodies) if b.intermediate_of is not None]
    for loads in (_random_loads(rng, len(freq), ndof, 2),
                  _random_loads(rng, len(freq), ndof, 1, inner)):
        reference, used = solvers.solve(system, freq, loads, observe, "direct")
        assert used == "direct"
        for f in range(len(freq)):  # frequency by frequency, constant loads
            alone, _ = solvers.solve(system, freq[f:f + 1], loads[f], observe, "direct")
            _close(alone, reference[f:f + 1])
        for method in ("modal", "complex-modal", "condensed", "sparse"):
            try:
                values, used = solvers.solve(system, freq, loads, observe, method)
            except vibiso.AnalysisError:
                continue  # this path does not apply to this model
            assert used == method
            _close(values, reference)
            sparse, _ = solvers.solve(system, freq, loads, scipy.sparse.csr_matrix(observe),
                                      method)
            _close(sparse, reference)


@PROPERTY
@given(systems(max_two_stage=3), st.floats(0.0, 0.3), st.data())
def test_every_path_takes_frequency_dependent_loads(system, eta, data):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    freq = data.draw(off_resonance_frequencies(system, count=3))
    _check_all_paths(system, freq, rng)
    proportional = dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(i, loss_factor=eta, damping=np.zeros(6)) for i in system.isolators))
    _check_all_paths(proportional, freq, rng)
    tabled = dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(i, table=FrequencyTable([1e-3, 1e5], rng.uniform(0.5, 2, (2, 6)),
                                                    rng.uniform(0, 0.3, (2, 6))))
        for i in system.isolators))
    _check_all_paths(tabled, freq, rng)


def test_loads_of_the_wrong_shape_are_refused(two_stage):
    with pytest.raises(vibiso.AnalysisError, match=r"loads must be \(ndof, nloads\)"):
        solvers.solve(two_stage, np.array([1.0, 2.0]), np.zeros((3, two_stage.ndof, 1)),
                      np.eye(two_stage.ndof))
