"""The solver plan (issue 17 item 3): nothing is written into a System, a plan belongs to
one System, and analyses that share a plan share its eigen-solution."""

from __future__ import annotations

import dataclasses
import pickle
from functools import cached_property

import numpy as np
import pytest

import vibiso
from tests.conftest import EXAMPLES
from vibiso.engine import eigen as engine_eigen
from vibiso.engine import solvers
from vibiso.engine.plan import Plan, plan_for
from vibiso.study.evaluate import evaluate_system
from vibiso.study.spec import read_study

FREQ = np.geomspace(1.0, 100.0, 40)


def _study(path="two_stage_optimise.toml"):
    return read_study(EXAMPLES / "studies" / path)


def test_a_system_pickles_to_the_same_bytes_after_every_analysis():
    system = vibiso.load(EXAMPLES / "paper_two_stage.toml")
    shocked = vibiso.load(EXAMPLES / "genset_on_raft.toml")
    before = pickle.dumps(system), pickle.dumps(shocked)
    vibiso.solve_modes(system)
    vibiso.frf(system, FREQ, ["machine.Fz"], ["machine.z"])
    vibiso.transmitted_forces(system, FREQ, "machine.Fz")
    vibiso.solve_static(system)
    vibiso.transmitted_summary(system, FREQ, "machine.Fz")
    vibiso.load_response(system, FREQ, np.eye(system.ndof)[:, 2])
    assert shocked.shock, "the example should define shock cases"
    vibiso.run_shock_cases(shocked)
    vibiso.solve_static(shocked)
    evaluate_system(system, _study())
    assert (pickle.dumps(system), pickle.dumps(shocked)) == before
    assert "_solver_cache" not in system.__dict__


def test_a_study_evaluation_leaves_its_model_as_it_was():
    model = vibiso.ParametrisedModel.read(EXAMPLES / "studies" / "two_stage.toml")
    system = model.system()
    before = pickle.dumps(model), pickle.dumps(system)
    study = _study()
    evaluation = vibiso.evaluate(model, study)
    assert evaluation.ok
    assert (pickle.dumps(model), pickle.dumps(system)) == before


def test_system_holds_no_cached_property():
    """Item 3: no derived value is computed into a System after it is built (its labels
    and body index are set once, in ``__post_init__``)."""
    cached = {name for name, value in vars(vibiso.System).items()
              if isinstance(value, cached_property)}
    assert cached == set()


def test_a_plan_of_another_system_is_refused():
    system = vibiso.load(EXAMPLES / "paper_two_stage.toml")
    other = dataclasses.replace(system)  # equal, but another object
    plan = Plan(other)
    assert plan_for(other, plan) is plan
    assert plan_for(system).system is system
    for run in (lambda: vibiso.solve_modes(system, plan=plan),
                lambda: vibiso.frf(system, FREQ, ["machine.Fz"], ["machine.z"], plan=plan),
                lambda: vibiso.transmitted_forces(system, FREQ, "machine.Fz", plan=plan),
                lambda: vibiso.solve_static(system, plan=plan),
                lambda: vibiso.check_decoupling(system, "machine", plan=plan)):
        with pytest.raises(vibiso.AnalysisError, match="this plan is for another System"):
            run()
    with pytest.raises(vibiso.AnalysisError, match="plan must be a vibiso Plan"):
        vibiso.solve_modes(system, plan="plan")


def test_analyses_sharing_a_plan_solve_the_eigenproblem_once(monkeypatch):
    system = vibiso.load(EXAMPLES / "paper_two_stage.toml")
    calls = []
    original = engine_eigen.solve_eigenpairs

    def counted(*args, **kwargs):
        calls.append(args[1:])
        return original(*args, **kwargs)

    monkeypatch.setattr(engine_eigen, "solve_eigenpairs", counted)
    plan = Plan(system)
    modes = vibiso.solve_modes(system, plan=plan)
    grid = np.geomspace(1.0, 100.0, 400)
    first = vibiso.frf(system, grid, ["machine.Fz"], ["machine.z"], plan=plan)
    forces = vibiso.transmitted_forces(system, grid, "machine.Fz", plan=plan)
    vibiso.check_forcing(system, vibiso.Forcing("f", 25.0, {"machine.Fz": 1.0}), modes=modes,
                         plan=plan)
    assert first.method == forces.method == "modal"
    assert len(calls) == 1 and plan.eigen_solutions == 1
    # without a shared plan each analysis solves its own
    vibiso.solve_modes(system)
    vibiso.frf(system, grid, ["machine.Fz"], ["machine.z"])
    assert len(calls) == 3


def test_auto_records_why_it_chose_and_explicit_methods_keep_their_name():
    system = vibiso.load(EXAMPLES / "paper_two_stage.toml")
    plan = Plan(system)
    auto = vibiso.frf(system, FREQ, ["machine.Fz"], ["machine.z"], plan=plan)
    assert auto.method in solvers.METHODS
    assert plan.decisions and plan.decisions[-1].startswith(f"auto chose {auto.method!r}")
    direct = vibiso.frf(system, FREQ, ["machine.Fz"], ["machine.z"], method="direct", plan=plan)
    assert direct.method == "direct" and len(plan.decisions) == 1


def _chain(count: int, per_body: int = 20) -> vibiso.System:
    """``count`` bodies in a row, each with ``per_body`` isolators to the ground or to the
    previous body (benchmarks/models.py's chain, smaller)."""
    rng = np.random.default_rng(1)
    bodies, isolators = [], []
    for n in range(count):
        bodies.append(vibiso.RigidBody(f"B{n}", 500.0, [40.0, 50.0, 60.0], [2.0 * n, 0.0, 0.5]))
        for k in range(per_body):
            point = [2.0 * n + rng.uniform(-0.8, 0.8), rng.uniform(-0.5, 0.5), 0.0]
            body_b = f"B{n - 1}" if n and k % 2 else "ground"
            isolators.append(vibiso.Isolator(f"I{n}.{k}", f"B{n}", point,
                                             [2e5, 2e5, 5e5, 0, 0, 0], loss_factor=0.08,
                                             body_b=body_b))
    return vibiso.System(tuple(bodies), tuple(isolators))


def test_a_sparse_model_gets_a_sparse_lu_by_cost():
    """A chain's K is banded: the cost estimate gives statics and a short FRF grid to the
    sparse LU, and the answers agree with the dense ones."""
    system = _chain(60)  # 360 DOF, 1,200 isolators
    plan = Plan(system)
    assert plan.static_method() == "sparse LU"
    (gravity,) = vibiso.solve_static(system, plan=plan)
    assert gravity.method == "sparse LU"
    dense = np.linalg.solve(plan.matrices.stiffness, plan.matrices.mass @ np.tile(
        [0, 0, -9.81, 0, 0, 0], 60))
    np.testing.assert_allclose(gravity.displacements, dense, rtol=1e-9,
                               atol=1e-12 * np.abs(dense).max())
    freq = np.array([2.0, 7.0, 15.0, 40.0])
    sparse = vibiso.frf(system, freq, ["B0.Fz"], ["B0.z", "B59.x"], plan=plan)
    assert sparse.method == "sparse"
    assert "eigen" not in plan.__dict__ and plan.eigen_solutions == 0
    direct = vibiso.frf(system, freq, ["B0.Fz"], ["B0.z", "B59.x"], method="direct", plan=plan)
    np.testing.assert_allclose(sparse.values, direct.values, rtol=1e-9)


def test_every_public_analysis_of_a_system_takes_a_plan():
    """Every public function of a System (but the assembly, which the plan holds) takes
    ``plan=`` as a keyword, so that a caller can share one plan across analyses."""
    import inspect

    missing = []
    for name in vibiso.__all__:
        value = getattr(vibiso, name)
        if not inspect.isfunction(value) or name == "assemble":
            continue
        params = inspect.signature(value).parameters
        if next(iter(params), None) == "system" and (
                "plan" not in params or params["plan"].kind is not inspect.Parameter.KEYWORD_ONLY):
            missing.append(name)
    assert not missing, missing
