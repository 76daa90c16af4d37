"""The foundation coupling in its primal (Schur) form on the condensed path agrees with
the dual form on the direct path (issue 8: every solver path against method="direct")."""

import sys
from pathlib import Path

import numpy as np
import pytest

import vibiso
from vibiso.analysis.foundation import plate_foundation, springs_foundation
from vibiso.analysis.foundation.coupling import foundation_response
from vibiso.model.foundation import Foundation

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "benchmarks"))
import models

RTOL = 1e-9
FREQ = np.geomspace(1.0, 1000.0, 12)


def _close(actual, desired):
    axes = tuple(range(1, desired.ndim))
    error = np.abs(actual - desired).max(axis=axes)
    scale = np.abs(desired).max(axis=axes)
    assert np.all(error <= RTOL * scale), (error / scale).max()


@pytest.fixture(scope="module")
def p2():
    return models.p2()


def _foundations(system):
    names = [iso.name for iso in system.isolators if iso.grounded]
    positions = np.array([iso.point_b for iso in system.isolators if iso.grounded])
    rng = np.random.default_rng(3)
    low_rank = rng.standard_normal((len(FREQ), 3 * len(names), 2)) * 1e-9
    return [
        springs_foundation(names, [1e9, 1e9, 1e9], loss_factor=0.02),
        springs_foundation(names, [1e7, 1e6, 1e8, 1e5, 2e5, 3e5], loss_factor=0.1),
        plate_foundation(names, 0.02, 2.1e11, 7850.0, positions=positions,
                                  coupled=True),
        Foundation(points=names, dofs=3, frequencies_hz=FREQ,
                   receptance=low_rank @ np.swapaxes(low_rank, 1, 2).conj()),
    ]


@pytest.mark.parametrize("case", range(4))
def test_primal_form_agrees_with_the_direct_dual_form(p2, case):
    foundation = _foundations(p2)[case]
    load = {"M1.Fz": 1.0, "M2.My": 0.5j}
    fast = foundation_response(p2, foundation, FREQ, load)
    reference = foundation_response(p2, foundation, FREQ, load, method="direct")
    assert fast.method == "condensed" and reference.method == "direct"
    _close(fast.forces, reference.forces)
    _close(fast.displacements, reference.displacements)
    _close(fast.displacements_at_points, reference.displacements_at_points)
    np.testing.assert_allclose(fast.input_power, reference.input_power, rtol=RTOL,
                               atol=RTOL * np.abs(reference.input_power).max())


def test_primal_form_with_zero_receptance_is_the_rigid_ground(p2):
    names = [iso.name for iso in p2.isolators if iso.grounded]
    zero = Foundation(points=names, dofs=3, frequencies_hz=[0.5, 2000.0],
                      receptance=np.zeros((2, 3 * len(names), 3 * len(names))))
    coupled = foundation_response(p2, zero, FREQ, "M1.Fz")
    rigid = vibiso.transmitted_forces(p2, FREQ, "M1.Fz", method="direct")
    assert coupled.method == "condensed"
    _close(coupled.forces, rigid.values[..., :3])
    assert isinstance(coupled, vibiso.FoundationResponse)
