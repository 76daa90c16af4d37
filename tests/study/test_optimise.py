"""Issue 10, "Done when: Decoupling": the optimiser finds the inclination of a symmetric
V-mounting that decouples lateral from roll motion, against a closed form derived here.

The closed form. Four mounts at (+-a, +-b, -h) from the CoG, each with stiffness k_p along
its p axis and k_r along its r axis (both in the y-z plane; k_q along x). The mounts at
y = +b are turned by +beta about x, so p = (0, -sin beta, cos beta) leans inwards and
r = (0, cos beta, sin beta); those at y = -b by -beta (the mirror image). A mount's
stiffness in y, z is k = k_p p p^T + k_r r r^T, so with s = sin beta, c = cos beta

    k_yy = k_p s^2 + k_r c^2,        k_yz = -/+ (k_p - k_r) s c   (y = +-b).

A roll rx = theta moves a point (y, z) by (dy, dz) = (-z theta, y theta), so the mount's
coupling of y to rx is K_y,rx = k_yy (-z) + k_yz y = h k_yy - b (k_p - k_r) s c for each of
the four (the sign of k_yz and of y flip together). Lateral and roll decouple when the
sum vanishes, i.e. when the pair's elastic axis passes through the CoG:

    h (k_p t^2 + k_r) = b (k_p - k_r) t,   t = tan beta,
    t = [b (k_p - k_r) -+ sqrt(b^2 (k_p - k_r)^2 - 4 h^2 k_p k_r)] / (2 h k_p).

(Harris' Shock and Vibration Handbook gives the same condition for inclined pairs.) The
mounts' rotational stiffnesses are zero in the example and the inertia has no products,
so nothing else couples y to rx.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import vibiso
from vibiso.study import optimise, read_study

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "examples" / "studies" / "inclined_pairs.toml"
STUDY = ROOT / "examples" / "studies" / "decouple.toml"


def closed_form_deg(b: float, h: float, k_p: float, k_r: float) -> tuple[float, float]:
    """Both decoupling inclinations (deg) of the V-mounting, smaller first."""
    root = math.sqrt(b ** 2 * (k_p - k_r) ** 2 - 4 * h ** 2 * k_p * k_r)
    return tuple(math.degrees(math.atan((b * (k_p - k_r) + sign * root) / (2 * h * k_p)))
                 for sign in (-1.0, 1.0))


@pytest.fixture(scope="module")
def model():
    return vibiso.ParametrisedModel.read(MODEL)


def _geometry(model):
    system = model.system()
    iso = system.isolators[0]
    b, h = abs(iso.point_a[1]), -iso.point_a[2]
    return b, h, model.parameters["k_p"], model.parameters["k_r"]


def test_the_closed_form_zeroes_the_coupling_stiffness(model):
    """The derived inclination makes the assembled K[y, rx] vanish (and 0 deg does not)."""
    low, high = closed_form_deg(*_geometry(model))
    for beta in (low, high):
        K = vibiso.assemble(model.system({"beta": beta})).stiffness
        assert abs(K[1, 3]) < 1e-9 * K[1, 1]
    K0 = vibiso.assemble(model.system({"beta": 0.0})).stiffness
    assert abs(K0[1, 3]) > 1e-2 * K0[1, 1]


def test_optimiser_finds_the_decoupling_inclination(model):
    study = read_study(STUDY)
    low, high = closed_form_deg(*_geometry(model))
    assert 0.0 < low < 30.0 < high          # one solution inside the bounds
    result = optimise(model, study)
    assert abs(result.parameters["beta"] - low) < 0.05
    assert min(result.best.purity.values()) >= 0.9999
    # never worse than the start; every constraint holds at the optimum
    assert result.best.objective <= result.start.objective
    assert result.best.constraints and all(m >= 0 for m in result.best.constraints.values())
    assert result.start.values["beta"] == model.parameters["beta"]


def test_seeded_multistart_is_reproducible_and_never_worse(model):
    data = {"variables": {"beta": {"lower": 0.0, "upper": 30.0}},
            "objective": {"decouple": ["machine.y", "machine.rx"]},
            "constraints": {"rated_load": True},
            "optimise": {"method": "SLSQP", "starts": 3, "seed": 7}}
    first = optimise(model, read_study(data))
    second = optimise(model, read_study(data))
    assert len(first.solves) == 3
    assert first.parameters == second.parameters
    assert [e.objective for e in first.history] == [e.objective for e in second.history]
    for solve in first.solves:
        assert solve.best.objective >= first.best.objective
    low, _ = closed_form_deg(*_geometry(model))
    assert abs(first.parameters["beta"] - low) < 0.05


def test_the_optimum_written_out_loads_back_decoupled(model, tmp_path):
    result = optimise(model, read_study(STUDY))
    path = result.write(model, tmp_path / "best.toml")
    modes = vibiso.solve_modes(vibiso.load(path))
    y = modes.dof_labels.index("machine.y")
    assert modes.kinetic_energy[y].max() >= 0.9999


def test_trust_constr_agrees(model):
    data = {"variables": {"beta": {"lower": 0.0, "upper": 30.0}},
            "objective": {"decouple": ["machine.y", "machine.rx"]},
            "optimise": {"method": "trust-constr", "tolerance": 1e-14}}
    result = optimise(model, read_study(data))
    low, _ = closed_form_deg(*_geometry(model))
    assert abs(result.parameters["beta"] - low) < 0.05
    assert result.best.objective <= result.start.objective


def test_an_unreachable_constraint_keeps_the_least_violating_design(model):
    """A frequency floor no design meets: the result says so instead of claiming success."""
    data = {"variables": {"beta": {"lower": 0.0, "upper": 30.0}},
            "objective": {"decouple": ["machine.y", "machine.rx"]},
            "constraints": {"min_hz": 1000.0}, "optimise": {"maxiter": 5}}
    result = optimise(model, read_study(data))
    assert not result.best.feasible
    assert result.to_dict()["constraints"]["min_hz"]["holds"] is False
    assert np.isfinite(result.best.objective)


@pytest.mark.slow
@pytest.mark.parametrize(("path", "at", "constraints"), [
    ("two_stage.toml", {"beta": 27.0, "k_upper": 8e6, "k_lower": 1.2e7, "h": 0.9},
     {"min_hz": 2.0, "max_hz": 50.0, "min_purity": 0.5}),
    ("inclined_pairs.toml", {"beta": 20.0, "k_p": 9e5, "k_q": 2.5e5, "k_r": 2.2e5},
     {"rated_load": True, "min_hz": 2.0, "clear_of_forcing": 0.1, "min_purity": 0.5}),
])
def test_analytic_gradients_agree_with_differences_of_the_evaluations(path, at, constraints):
    """The optimiser's analytic gradients (every supported term and margin) against central
    differences of the evaluations themselves."""
    from vibiso.study.evaluate import evaluate
    from vibiso.study.gradient import gradients

    model = vibiso.ParametrisedModel.read(ROOT / "examples" / "studies" / path)
    study = read_study({
        "variables": {name: {"lower": 0.1 * v, "upper": 10 * v} for name, v in at.items()},
        "objective": {"decouple": ["machine.y", "machine.rx"],
                      "frequencies": {"below": 20.0}, "weights": {"frequencies": 0.5}},
        "constraints": constraints})
    names = study.constraints.names
    e = evaluate(model, study, at)
    terms, jac = gradients(model, study, e, names)
    for n, name in enumerate(study.variable_names):
        step = 1e-5 * at[name]
        hi = evaluate(model, study, {**at, name: at[name] + step})
        lo = evaluate(model, study, {**at, name: at[name] - step})
        for term, grad in terms.items():
            fd = (hi.terms[term] - lo.terms[term]) / (2 * step)
            assert grad[n] == pytest.approx(fd, rel=1e-5, abs=1e-9 * abs(e.terms[term]) / step)
        for c, margin in enumerate(names):
            fd = (hi.constraints[margin] - lo.constraints[margin]) / (2 * step)
            assert jac[c, n] == pytest.approx(fd, rel=1e-5, abs=1e-12 / step)


@pytest.mark.slow
def test_pareto_front_of_isolation_against_decoupling(model):
    """Minimise the transmissibility with the decoupling bounded (epsilon-constraint): the
    front is non-dominated, and no design of a fine grid over beta dominates any of it."""
    from vibiso.study.evaluate import evaluate

    study = read_study({"variables": {"beta": {"lower": 0.0, "upper": 30.0}},
                        "objective": {"decouple": ["machine.y", "machine.rx"],
                                      "transmitted": "forcing"},
                        "pareto": {"objectives": ["transmitted", "decouple"], "points": 5}})
    result = optimise(model, study)
    front = result.pareto
    assert len(front) == 5
    t = [e.terms["transmitted"] for e in front]
    d = [e.terms["decouple"] for e in front]
    assert t == sorted(t) and d == sorted(d, reverse=True)
    assert d[-1] < 1e-8                      # one end: the decoupled design
    grid = [evaluate(model, study, {"beta": b}) for b in np.linspace(0.0, 30.0, 121)]
    for e in front:
        for g in grid:
            assert not (g.terms["transmitted"] < e.terms["transmitted"] * (1 - 1e-4)
                        and g.terms["decouple"] < e.terms["decouple"] - 1e-6)
    pytest.importorskip("jinja2")
    from vibiso.report.study import study_section

    section = study_section(result)
    xs = section.figures["fig-study-pareto"]["data"][0]["x"]
    assert xs == pytest.approx(t)


@pytest.mark.slow
@pytest.mark.parametrize("gradients", ["auto", "differences"])
@pytest.mark.parametrize("start", [0.0, 5.0, 29.5])
def test_never_worse_than_the_start_and_constraints_hold(model, start, gradients):
    """From any start, either way of taking gradients, with a weighted second term and a
    frequency ceiling that binds (the highest mode rises with beta)."""
    study = read_study({
        "variables": {"beta": {"lower": 0.0, "upper": 30.0, "start": start}},
        "objective": {"decouple": ["machine.y", "machine.rx"],
                      "frequencies": {"below": 12.0}, "weights": {"frequencies": 0.5}},
        "constraints": {"rated_load": True, "min_hz": 2.0, "max_hz": 11.3},
        "optimise": {"gradients": gradients}})
    result = optimise(model, study)
    s, b = result.start, result.best
    assert s.objective == pytest.approx(s.terms["decouple"] + 0.5 * s.terms["frequencies"])
    if s.feasible:
        assert b.objective <= s.objective
    assert b.feasible and all(m >= 0 for m in b.constraints.values())
    assert ("analytic gradients" in result.method) == (gradients == "auto")
