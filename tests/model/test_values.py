"""The model's values: they live in model/, a System holds only them, and a System
carries no state beyond what its construction set (its labels and index used, its
pickle is the same; the analyses' side is the solver plan's test)."""

from __future__ import annotations

import dataclasses
import functools
import pickle

import numpy as np
import pytest

import vibiso
from tests.conftest import EXAMPLES
from vibiso.errors import ModelError
from vibiso.model.system import System


@pytest.mark.parametrize("name", ["LoadCase", "Forcing", "ShockCase", "Pulse", "Record",
                                  "Point", "Foundation", "System"])
def test_the_values_a_model_file_describes_live_in_model(name):
    assert getattr(vibiso, name).__module__.startswith("vibiso.model.")


def test_values_have_no_analysis_methods():
    assert not hasattr(vibiso.ShockCase, "run")
    for method in ("receptance_at", "dynamic_stiffness_at", "receptance_model", "springs",
                   "infinite_plate"):
        assert not hasattr(vibiso.Foundation, method), method


def test_system_has_no_cached_property():
    cached = [name for name, value in vars(System).items()
              if isinstance(value, functools.cached_property)]
    assert cached == []


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.stem)
def test_a_system_gains_no_attributes_after_construction(path):
    system = vibiso.load(path)
    before, pickled = dict(vars(system)), pickle.dumps(system)
    assert system.dof_labels[0] == f"{system.bodies[0].name}.x"
    assert system.body(system.bodies[-1].name) is system.bodies[-1]
    assert system.body_index[system.bodies[-1].name] == len(system.bodies) - 1
    assert vars(system).keys() == before.keys()
    assert pickle.dumps(system) == pickled


def test_a_changed_copy_has_its_own_labels(single_stage):
    other = dataclasses.replace(single_stage, bodies=[dataclasses.replace(
        single_stage.bodies[0], name="other")], isolators=[dataclasses.replace(
            iso, body_a="other") for iso in single_stage.isolators])
    assert other.dof_labels[0] == "other.x" and other.body_index == {"other": 0}


@pytest.mark.parametrize(("key", "value"), [
    ("load_cases", ["not a load case"]),
    ("forcing", [vibiso.LoadCase("g")]),
    ("shock", [vibiso.LoadCase("g")]),
    ("points", [vibiso.LoadCase("g")]),
    ("foundation", vibiso.LoadCase("g")),
])
def test_system_checks_its_fields_against_the_model_classes(single_stage, key, value):
    with pytest.raises(ModelError, match=rf"{key}\[0\]: expected a \w+, got"):
        dataclasses.replace(single_stage, **{key: value})


class _Rigid:
    """A user's own receptance model: anything with dofs, npoints and receptance_at."""

    dofs, npoints = 3, 1

    def receptance_at(self, frequencies_hz):
        return np.zeros((len(np.atleast_1d(frequencies_hz)), 3, 3), dtype=complex)


def test_a_foundation_takes_any_receptance_model():
    from vibiso.analysis.foundation import receptance_at

    foundation = vibiso.Foundation(points=["I1"], model=_Rigid())
    assert receptance_at(foundation, [1.0, 2.0]).shape == (2, 3, 3)
    with pytest.raises(ModelError, match="expected a foundation model"):
        vibiso.Foundation(points=["I1"], model=object())
