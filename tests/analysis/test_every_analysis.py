"""Every analysis on every solver path gives the direct solve's numbers.

frf, transmitted forces, load response, unbalance, engine orders, base
motion and random vibration all go through the one dispatch
(vibiso.engine.solvers.solve); here each runs on random models with each
path that applies and is compared with ``method="direct"``, norm-wise at
each frequency (a curve that is zero by symmetry is roundoff in every path).
"""

import dataclasses

import numpy as np
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

import vibiso
from tests.strategies import off_resonance_frequencies, systems
from vibiso.analysis.base_motion import BaseMotion, base_motion_response
from vibiso.analysis.excitation import (
    EngineOrder,
    Unbalance,
    load_response,
    order_response,
    unbalance_response,
)
from vibiso.analysis.random_vibration import random_response
from vibiso.model.frequency_table import FrequencyTable
from vibiso.model.units import angular

RTOL = 1e-9
PATHS = ("modal", "complex-modal", "condensed", "sparse")
PROPERTY = settings(max_examples=12, deadline=None,
                    phases=[Phase.explicit, Phase.reuse, Phase.generate])


def _close(actual, desired, floor=0.0):
    """Norm-wise at each frequency; ``floor`` (nfreq,) adds to the scale where the result
    is a small difference of terms of that size."""
    axes = tuple(range(1, desired.ndim))
    error = np.abs(actual - desired).max(axis=axes, initial=0.0)
    scale = np.abs(desired).max(axis=axes, initial=0.0) + floor
    assert np.all(error <= RTOL * scale), (error / np.where(scale > 0, scale, 1)).max()


def _same_load_response(a, b):
    for name in ("displacements", "deflections", "forces", "transmitted"):
        _close(getattr(a, name), getattr(b, name))


def _analyses(system, freq):
    """Each analysis as ``method -> result`` and a comparison of two results."""
    body = system.bodies[0]
    labels = [f"{b.name}.{load}" for b in system.bodies for load in ("Fx", "Fz", "My")]
    load = np.zeros(system.ndof, dtype=complex)
    load[[0, 2, 4]] = [1.0, 0.5j, 0.2]
    unbalance = Unbalance(body.name, body.cog + [0.1, 0.0, 0.2], [1.0, 0.3, 0.0], 0.05)
    order = EngineOrder(2.0, body.name, force=[1.0, 0.5, 0.0], moment=[0.0, 0.0, 2.0])
    other = EngineOrder(1.0, body.name, force=[0.0, 0.0, 3.0])
    base = BaseMotion(acceleration=[0.1, 0.0, 1.0, 0.0, 0.2j, 0.0], about=[0.3, 0.0, -0.2])
    grid = np.unique(freq)
    dofs = list(system.dof_labels)
    yield ("frf", lambda m: vibiso.frf(system, freq, labels, dofs, method=m),
           lambda a, b: _close(a.values, b.values))
    yield ("transmitted", lambda m: vibiso.transmitted_forces(system,
        freq, {labels[0]: 1.0, labels[1]: 0.5j}, method=m), lambda a, b: _close(a.values, b.values))
    yield ("load", lambda m: load_response(system, freq, load, method=m), _same_load_response)
    yield ("unbalance", lambda m: unbalance_response(system, 60 * freq, unbalance, method=m),
           _same_load_response)

    def same_orders(a, b):
        for ra, rb in zip(a.responses, b.responses):
            _same_load_response(ra, rb)

    yield ("orders", lambda m: order_response(system, 30 * freq, [order, other], method=m),
           same_orders)
    # Base motion: well below the modes the bodies move with the ground, and each element's
    # deflection and force is the small difference of its two sides' large motions (every
    # path and the direct solve alike), so those are compared on the scale of the terms
    # that cancel: the ground's motion, and the stiffest element's force for it.
    w2 = angular(freq) ** 2
    lever = 1.0 + max(np.abs(iso.point_b - base.about).max() for iso in system.isolators)
    ground = np.abs(base.acceleration).max() * lever / w2
    stiffest = max(np.abs(iso.stiffness).max() * 2.3 + np.sqrt(w2).max()
                   * np.abs(iso.damping).max() for iso in system.isolators)

    def same_base(a, b):
        _close(a.displacements, b.displacements)
        _close(a.deflections, b.deflections, ground)
        _close(a.forces, b.forces, stiffest * ground)
        _close(a.transmitted, b.transmitted, stiffest * ground)

    yield ("base motion", lambda m: base_motion_response(system, freq, base, method=m),
           same_base)

    def same_random(a, b):
        for name in ("displacement_psd", "deflection_psd", "force_psd", "transmitted_psd"):
            _close(getattr(a, name), getattr(b, name))

    if len(grid) >= 2:
        yield ("random", lambda m: random_response(system, grid, 2.0, load, method=m),
               same_random)


def _check(system, freq):
    ran = set()
    for name, run, same in _analyses(system, freq):
        reference = run("direct")
        assert reference.method == "direct" if hasattr(reference, "method") else True
        for path in PATHS:
            try:
                result = run(path)
            except vibiso.AnalysisError as err:
                assert "path needs" in str(err), err  # the path does not apply to this model
                continue
            if hasattr(result, "method"):
                assert result.method == path, (name, result.method)
            try:
                same(result, reference)
            except AssertionError as err:
                raise AssertionError(f"{name} on the {path} path: {err}") from None
            ran.add(path)
    return ran


@PROPERTY
@given(systems(max_two_stage=2, max_bodies=2), st.floats(0.0, 0.3), st.data())
def test_every_analysis_on_every_path(system, eta, data):
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    freq = data.draw(off_resonance_frequencies(system, count=3))
    proportional = dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(i, loss_factor=eta, damping=np.zeros(6)) for i in system.isolators))
    assert "modal" in _check(proportional, freq)
    structural = dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(i, loss_factor=0.01 + 0.3 * rng.random(), damping=np.zeros(6))
        for i in system.isolators))
    _check(structural, freq)
    tabled = dataclasses.replace(system, isolators=tuple(
        dataclasses.replace(i, table=FrequencyTable([1e-3, 1e5], rng.uniform(0.5, 2, (2, 6)),
                                                    rng.uniform(0, 0.3, (2, 6))))
        for i in system.isolators))
    assert {"condensed", "sparse"} <= _check(tabled, freq)
