"""Issue 10, "Done when: Tolerances": Monte Carlo of a single-DOF mount's natural frequency.

A mass m on one mount at its CoG whose stiffness k = k0 (1 + c Z), Z standard normal,
has its vertical frequency f = f0 sqrt(1 + c Z) (the other five modes scale the same way,
far above). The analytic moments: E[f]/f0 = E[sqrt(1 + c Z)] and E[f^2]/f0^2 =
E[1 + c Z] = 1, so CoV = sqrt(1 - E[sqrt(1 + c Z)]^2) / E[sqrt(1 + c Z)]. E[sqrt(1 + cZ)]
is computed here by Gauss-Hermite quadrature (exact up to the chance 1 + c Z < 0, which
is P(Z < -1/c) = 3e-7 for c = 0.2, below the test's tolerance); its series is
1 - c^2/8 - 15 c^4/128 - ... With c = 0.2 the exact CoV, 0.10250, is 2.5 % above the
first-order c/2 = 0.1, so a 1 % agreement checks the sampling of the nonlinearity, not
only the linearised spread.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import vibiso
from vibiso.study import read_study, run_tolerance, tolerance
from vibiso.study.evaluate import Perturbation

COV = 0.2
MASS, K0 = 100.0, 1.0e5


def single_dof():
    return vibiso.ParametrisedModel.read({
        "parameters": {"k": K0},
        "bodies": [{"name": "m", "mass": MASS, "inertia": [10.0, 10.0, 10.0]}],
        "isolators": [{"name": "mount", "body_a": "m", "point_a": [0.0, 0.0, 0.0],
                       "stiffness": ["k", "100*k", "100*k", "1000*k", "1000*k", "1000*k"]}]})


def analytic(c: float) -> tuple[float, float]:
    """(E[f]/f0, CoV of f) for k = k0 (1 + c Z)."""
    z, w = np.polynomial.hermite_e.hermegauss(160)
    w = w / math.sqrt(2 * math.pi)
    inside = 1 + c * z > 0
    mean = float(np.sum(w[inside] * np.sqrt(1 + c * z[inside])))
    return mean, math.sqrt(1 - mean ** 2) / mean


def test_the_reference_is_the_series_and_differs_from_first_order():
    mean, cov = analytic(COV)
    assert mean == pytest.approx(1 - COV ** 2 / 8 - 15 * COV ** 4 / 128, abs=5e-5)
    assert cov / (COV / 2) - 1 > 0.02


@pytest.mark.slow
def test_monte_carlo_mean_and_cov_of_the_frequency():
    """Scrambled Sobol points, 256 of them: both moments to 1 % (they agree to 0.15 %)."""
    model = single_dof()
    study = read_study({"tolerance": {"samples": 256, "seed": 3, "method": "sobol",
                                      "stiffness": {"cov": COV}}})
    result = run_tolerance(model, study)
    f0 = math.sqrt(K0 / MASS) / (2 * math.pi)
    assert result.nominal.frequencies_hz[0] == pytest.approx(f0, rel=1e-12)
    stats = result.frequency_statistics()[0]
    mean, cov = analytic(COV)
    assert stats.mean / f0 == pytest.approx(mean, rel=0.01)
    assert stats.cov == pytest.approx(cov, rel=0.01)
    assert result.failed == 0
    # the median of f is f0 sqrt(1 + c * 0) = f0, as the map is monotonic
    assert stats.percentiles[50.0] == pytest.approx(f0, rel=0.01)
    again = run_tolerance(model, study)
    assert np.array_equal(again.frequencies_hz, result.frequencies_hz)


@pytest.mark.slow
@pytest.mark.parametrize("method", ["halton", "random"])
def test_other_samplers_agree_within_their_sampling_error(method):
    """Halton points like Sobol's, to 1 %; pseudo-random sampling's mean to three of its
    standard errors, cov / sqrt(N) (its CoV converges too slowly for a fast test: the
    long lower tail of sqrt(1 + c Z) makes its error several times 1/sqrt(2N))."""
    model = single_dof()
    n = 1024
    study = read_study({"tolerance": {"samples": n, "seed": 5, "method": method,
                                      "stiffness": {"cov": COV}}})
    stats = run_tolerance(model, study).frequency_statistics()[0]
    f0 = math.sqrt(K0 / MASS) / (2 * math.pi)
    mean, cov = analytic(COV)
    if method == "halton":
        assert stats.cov == pytest.approx(cov, rel=0.01)
    assert stats.mean / f0 == pytest.approx(mean, rel=3 * cov / math.sqrt(n))


def test_probability_of_violating_a_frequency_floor():
    """P(f < f_min) = P(Z < ((f_min/f0)^2 - 1)/c), the normal CDF."""
    from scipy.stats import norm

    model = single_dof()
    f0 = math.sqrt(K0 / MASS) / (2 * math.pi)
    floor = 0.95 * f0
    study = read_study({"tolerance": {"samples": 512, "seed": 1, "stiffness": {"cov": COV}},
                        "constraints": {"min_hz": floor}})
    result = run_tolerance(model, study)
    expected = norm.cdf(((floor / f0) ** 2 - 1) / COV)
    assert result.violation()["min_hz"] == pytest.approx(expected, abs=0.01)


def test_the_samples_scatter_what_they_say():
    """Each kind of scatter has the asked standard deviation and is independent of the others."""
    spec = read_study({"tolerance": {"samples": 4096, "seed": 2, "stiffness": {"cov": 0.1},
                                     "mass": {"cov": 0.05}, "cog": {"std": 0.01},
                                     "position": {"std": 0.002}}}).tolerance
    samples = tolerance.tolerance_samples(spec, 4, 2)
    stiffness = np.array([p.stiffness for p in samples])
    cog = np.array([p.cog for p in samples]).reshape(len(samples), -1)
    assert stiffness.std(axis=0) == pytest.approx(np.full(4, 0.1), rel=0.03)
    assert np.array([p.mass for p in samples]).std(axis=0) == pytest.approx([0.05] * 2, rel=0.03)
    assert cog.std(axis=0) == pytest.approx(np.full(6, 0.01), rel=0.03)
    assert np.array([p.position for p in samples]).std() == pytest.approx(0.002, rel=0.03)
    assert abs(np.corrcoef(stiffness[:, 0], cog[:, 0])[0, 1]) < 0.05


def test_a_perturbed_mass_shifts_the_frequency_as_one_over_its_root():
    model = single_dof()
    from vibiso.study.evaluate import evaluate

    study = read_study({})
    p = Perturbation(stiffness=np.ones(1), mass=np.array([1.21]), cog=np.zeros((1, 3)),
                     position=np.zeros((1, 3)))
    nominal = evaluate(model, study).frequencies_hz[0]
    assert evaluate(model, study, perturbation=p).frequencies_hz[0] == pytest.approx(
        nominal / 1.1, rel=1e-12)
