"""Issue 10, "Done when: Bad input", and the catalogue and sweep against independent values."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest

import vibiso
from vibiso import ModelError
from vibiso.cli import main
from vibiso.io.catalogue import read_catalogue
from vibiso.study import optimise, read_study, run_sweep
from vibiso.study.evaluate import evaluate

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "examples" / "studies" / "inclined_pairs.toml"
CATALOGUE = ROOT / "examples" / "catalogue" / "mounts.csv"


@pytest.fixture(scope="module")
def model():
    return vibiso.ParametrisedModel.read(MODEL)


def _check(model, data):
    study = read_study(data, file="study.toml")
    return optimise(model, study)


def test_unknown_parameter_is_named(model):
    with pytest.raises(ModelError, match=r'study.toml: variables.betta: unknown parameter '
                                         r'"betta" \(did you mean "beta"\?\)'):
        _check(model, {"variables": {"betta": {"lower": 0, "upper": 30}},
                       "objective": {"decouple": ["machine.y"]}})


def test_reversed_bounds_are_named():
    with pytest.raises(ModelError, match=r"study.toml: variables.beta: bounds reversed"):
        read_study({"variables": {"beta": {"lower": 30.0, "upper": 0.0}}}, file="study.toml")


def test_a_start_outside_its_bounds_is_named(model):
    with pytest.raises(ModelError, match=r"variables.beta.start: the start 40 is outside its "
                                         r"bounds \[0, 30\]"):
        read_study({"variables": {"beta": {"lower": 0.0, "upper": 30.0, "start": 40.0}}})
    # the model's own value (25) outside the bounds
    with pytest.raises(ModelError, match=r"variables.beta: the start 25 \(the model's value\) "
                                         r"is outside its bounds \[0, 10\]"):
        _check(model, {"variables": {"beta": {"lower": 0.0, "upper": 10.0}},
                       "objective": {"decouple": ["machine.y"]}})


def test_an_unknown_dof_is_named(model):
    with pytest.raises(ModelError, match=r'objective.decouple: unknown DOF "machine.ry2" '
                                         r'\(did you mean "machine.ry"\?\)'):
        _check(model, {"variables": {"beta": {"lower": 0, "upper": 30}},
                       "objective": {"decouple": ["machine.ry2"]}})


def test_a_catalogue_missing_a_column_names_it_and_the_file(tmp_path):
    path = tmp_path / "mounts.csv"
    path.write_text("part,rated_load,stiffness_p,stiffness_q,loss_factor\nA,1000,1e5,1e5,0.1\n")
    with pytest.raises(ModelError, match=r"mounts.csv: no stiffness_r column"):
        read_catalogue(path)
    study = tmp_path / "study.toml"
    study.write_text('[[choices]]\nisolators = ["I1"]\ncatalogue = "mounts.csv"\n')
    with pytest.raises(ModelError, match=r"mounts.csv: no stiffness_r column"):
        read_study(study)


@pytest.mark.parametrize(("data", "match"), [
    ({"objective": {"decoupel": ["machine.y"]}}, r'objective.decoupel: unknown key \(did you '
                                                  r'mean "decouple"\?\)'),
    ({"optimise": {"method": "nelder"}}, r"optimise.method: expected one of SLSQP"),
    ({"tolerance": {"samples": 100}}, r"tolerance.samples: a Sobol sequence takes a power of 2"),
    ({"sweep": {"beta": {"start": 0, "stop": 1}}}, r"sweep.beta.num: missing"),
    ({"constraints": {"min_hz": 5.0, "max_hz": 2.0}}, r"constraints.min_hz: bounds reversed"),
    ({"variables": {"beta": {"lower": 0.0}}}, r"variables.beta.upper: missing"),
])
def test_other_study_file_mistakes(data, match):
    with pytest.raises(ModelError, match=match):
        read_study(data)


def test_an_unknown_isolator_in_a_choice(model):
    data = {"choices": [{"isolators": ["I9"], "catalogue": str(CATALOGUE)}],
            "objective": {"transmitted": "forcing"}}
    with pytest.raises(ModelError, match=r'choices\[0\].isolators: unknown isolator "I9"'):
        _check(model, data)


def test_the_shipped_catalogue_reads_its_columns():
    catalogue = read_catalogue(CATALOGUE)
    part = catalogue.part("GM-040")
    assert part.rated_load == 4000.0
    assert part.stiffness.tolist() == [5e5, 1.6e5, 1.6e5, 0.0, 0.0, 0.0]
    assert part.price == 19.0
    assert part.max_deflection == 0.010


def test_catalogue_choice_is_the_best_of_every_part(model):
    """The global search's part is the best feasible one found by trying them all."""
    study = read_study(ROOT / "examples" / "studies" / "catalogue.toml")
    result = optimise(model, study)
    every = [evaluate(model, study, parts={"mounts": p}) for p in study.choices[0].catalogue.names]
    feasible = [e for e in every if e.feasible]
    best = min(feasible, key=lambda e: e.objective)
    assert result.parts == best.parts
    assert result.best.feasible


def test_a_sweep_of_a_mounts_stiffness_gives_root_k_over_m():
    """Vertical frequency of a mass on one mount at its CoG: sqrt(k/m) / 2 pi."""
    model = vibiso.ParametrisedModel.read({
        "parameters": {"k": 1e5, "m": 100.0},
        "bodies": [{"name": "b", "mass": "m", "inertia": [10.0, 10.0, 10.0]}],
        "isolators": [{"name": "i", "body_a": "b", "point_a": [0.0, 0.0, 0.0],
                       "stiffness": ["k", "100*k", "100*k", "1e3*k", "1e3*k", "1e3*k"]}]})
    study = read_study({"sweep": {"k": [1e5, 4e5], "m": [100.0, -1.0, 400.0]}})
    result = run_sweep(model, study)
    assert result.points.tolist() == [list(p) for p in itertools.product([1e5, 4e5],
                                                                         [100.0, -1.0, 400.0])]
    for (k, m), e in zip(result.points, result.evaluations):
        if m < 0:       # a design that fails is reported, and the sweep goes on
            assert not e.ok and "mass" in e.error
            continue
        assert e.frequencies_hz[0] == pytest.approx(math.sqrt(k / m) / (2 * math.pi), rel=1e-12)
    assert np.isnan(result.frequencies_hz[1]).all()


def test_cli_optimise_json_and_written_model(tmp_path, capsys):
    out = tmp_path / "best.toml"
    study = ROOT / "examples" / "studies" / "decouple.toml"
    assert main(["optimise", str(MODEL), "--study", str(study), "-o", str(out), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) >= {"parameters", "objective", "constraints"}
    assert set(data["objective"]) == {"start", "optimum"}
    assert data["objective"]["optimum"] <= data["objective"]["start"]
    assert all(c["holds"] for c in data["constraints"].values())
    modes = vibiso.solve_modes(vibiso.load(out))
    assert modes.kinetic_energy[modes.dof_labels.index("machine.y")].max() >= 0.9999
    # --set moves the start
    assert main(["optimise", str(MODEL), "--study", str(study), "--set", "beta=20",
                 "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["objective"]["start"] != data["objective"]["start"]


def test_cli_sweep_and_tolerance_tables(capsys):
    assert main(["sweep", str(MODEL), "--study",
                 str(ROOT / "examples" / "studies" / "sweep.toml")]) == 0
    text = capsys.readouterr().out
    assert "purity machine.y" in text
    assert main(["tolerance", str(MODEL), "--study",
                 str(ROOT / "examples" / "studies" / "tolerance.toml"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["samples"] == 64 and data["failed"] == 0
    assert set(data["violation"]) == {"rated_load", "min_hz"}


def test_cli_study_error_is_one_line(capsys, tmp_path):
    study = tmp_path / "s.toml"
    study.write_text("[variables]\nbeta = { lower = 40.0, upper = 0.0 }\n")
    assert main(["optimise", str(MODEL), "--study", str(study)]) == 1
    assert "variables.beta: bounds reversed" in capsys.readouterr().err


def test_report_section_of_each_study(tmp_path, model):
    pytest.importorskip("jinja2")
    pytest.importorskip("plotly")
    from vibiso.report.study import study_section, write_study_report

    study = read_study(ROOT / "examples" / "studies" / "decouple.toml")
    result = optimise(model, study)
    section = study_section(result)
    assert "13.6441" in section.html and {"fig-study-convergence", "fig-study-parameters"} <= set(
        section.figures)
    path = write_study_report(model.system(result.parameters), result, tmp_path / "r.html")
    page = path.read_text()
    assert 'id="study"' in page and "fig-study-convergence" in page


def test_frequency_placement_terms_and_margins(model):
    """Each term and margin as its definition reads, from the model's own modes."""
    study = read_study({"objective": {"frequencies": {"clear": True}},
                        "constraints": {"clear_of_forcing": 0.1, "min_hz": 3.0,
                                        "max_hz": 30.0}})
    e = evaluate(model, study, {"beta": 20.0})
    system = model.system({"beta": 20.0})
    f = vibiso.solve_modes(system).frequencies_hz
    forcing = system.forcing[0].frequency_hz
    assert forcing == 25.0                               # 1500 rpm, first order
    assert e.terms["frequencies"] == pytest.approx(-np.abs(np.log(f / forcing)).min())
    assert e.constraints["clear_of_forcing"] == pytest.approx(np.abs(f / forcing - 1).min() - 0.1)
    assert e.constraints["min_hz"] == pytest.approx(f.min() / 3.0 - 1)
    assert e.constraints["max_hz"] == pytest.approx(1 - f.max() / 30.0)
    below = evaluate(model, read_study({"objective": {"frequencies": {"below": 10.0}}}))
    highest = vibiso.solve_modes(model.system()).frequencies_hz.max()
    assert below.terms["frequencies"] == pytest.approx(highest / 10.0)


def test_workers_without_dask_say_how_to_install(monkeypatch, capsys):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)   # as if not installed
    assert main(["sweep", str(MODEL), "--study", str(ROOT / "examples" / "studies" /
                                                     "sweep.toml"), "--workers", "2"]) == 1
    assert 'pip install "vibiso[distributed]"' in capsys.readouterr().err


@pytest.mark.parametrize(("command", "study", "figure"), [
    ("sweep", "sweep.toml", "fig-study-purity"),
    ("tolerance", "tolerance.toml", "fig-study-histogram"),
])
def test_cli_report_of_a_sweep_and_a_tolerance_analysis(tmp_path, capsys, command, study,
                                                        figure):
    pytest.importorskip("jinja2")
    pytest.importorskip("plotly")
    out = tmp_path / "study.html"
    assert main([command, str(MODEL), "--study", str(ROOT / "examples" / "studies" / study),
                 "--report", str(out), "--json"]) == 0
    page = out.read_text()
    assert 'id="study"' in page and figure in page
    assert json.loads(capsys.readouterr().out)


def test_decoupling_in_a_frame(model):
    """The example's inertia has no products: its principal frame is the global one."""
    dofs = ["machine.y", "machine.rx"]
    glob = evaluate(model, read_study({"objective": {"decouple": dofs}}))
    principal = evaluate(model, read_study({"objective": {"decouple": dofs,
                                                          "frame": "principal"}}))
    assert principal.purity == pytest.approx(glob.purity, rel=1e-12)
    with pytest.raises(ModelError, match=r"objective.frame"):
        _check(model, {"variables": {"beta": {"lower": 0, "upper": 30}},
                       "objective": {"decouple": dofs, "frame": "sideways"}})


def test_transmissibility_terms_against_the_single_dof_closed_form():
    """A mass on one mount at its CoG with loss factor eta, driven vertically:
    T = |1 + i eta| / |1 + i eta - r^2|, r = f / f_n, at the forcing frequency and as the
    largest over a band (on the same log-spaced grid)."""
    k, m, eta = 1e5, 100.0, 0.1
    model = vibiso.ParametrisedModel.read({
        "parameters": {"k": k},
        "bodies": [{"name": "b", "mass": m, "inertia": [10.0, 10.0, 10.0]}],
        "isolators": [{"name": "i", "body_a": "b", "point_a": [0.0, 0.0, 0.0],
                       "stiffness": ["k", "100*k", "100*k", "1e3*k", "1e3*k", "1e3*k"],
                       "loss_factor": eta}],
        "forcing": [{"name": "hum", "frequency_hz": 12.0, "input": "b.Fz"}]})
    fn = math.sqrt(k / m) / (2 * math.pi)

    def closed(f):
        r = np.asarray(f) / fn
        return np.abs(1 + 1j * eta) / np.abs(1 + 1j * eta - r ** 2)

    at = evaluate(model, read_study({"objective": {"transmitted": "forcing"}}))
    assert at.transmissibility["hum"] == pytest.approx(closed(12.0), rel=1e-9)
    band = evaluate(model, read_study({"objective": {"transmitted": {"band": [3.0, 8.0],
                                                                     "points": 41}}}))
    assert band.terms["transmitted"] == pytest.approx(closed(np.geomspace(3, 8, 41)).max(),
                                                      rel=1e-9)


def test_static_terms_and_margins_against_the_sag_of_one_mount():
    """Weight m g on one mount of stiffness k: sag m g / k, load ratio m g / rated."""
    k, m, rated = 1e5, 100.0, 2000.0
    model = vibiso.ParametrisedModel.read({
        "parameters": {"k": k},
        "bodies": [{"name": "b", "mass": m, "inertia": [10.0, 10.0, 10.0]}],
        "isolators": [{"name": "i", "body_a": "b", "point_a": [0.0, 0.0, 0.0],
                       "stiffness": ["k", "100*k", "100*k", "1e3*k", "1e3*k", "1e3*k"],
                       "rated_load": rated, "max_deflection": 0.02}]})
    study = read_study({"objective": {"deflection": True},
                        "constraints": {"rated_load": True, "max_deflection": True}})
    e = evaluate(model, study)
    weight = m * 9.81
    assert e.terms["deflection"] == pytest.approx(1e3 * weight / k, rel=1e-9)
    assert e.constraints["rated_load"] == pytest.approx(1 - weight / rated, rel=1e-9)
    assert e.constraints["max_deflection"] == pytest.approx(1 - weight / k / 0.02, rel=1e-9)
    fixed = evaluate(model, read_study({"constraints": {"max_deflection": 0.005}}))
    assert fixed.constraints["max_deflection"] == pytest.approx(1 - weight / k / 0.005)
    assert not fixed.feasible


def test_the_chosen_parts_are_written_into_the_model_file(model, tmp_path, capsys):
    from vibiso.study.evaluate import build_design

    study_path = ROOT / "examples" / "studies" / "catalogue.toml"
    out = tmp_path / "best.toml"
    assert main(["optimise", str(MODEL), "--study", str(study_path), "-o", str(out),
                 "--json"]) == 0
    parts = json.loads(capsys.readouterr().out)["parts"]
    assert parts == {"mounts": "GM-040"}
    written = vibiso.load(out)
    expected = build_design(model, read_study(study_path), {}, parts)
    for a, b in zip(written.isolators, expected.isolators):
        assert np.array_equal(a.stiffness, b.stiffness)
        assert (a.rated_load, a.loss_factor, a.max_deflection) == (
            b.rated_load, b.loss_factor, b.max_deflection)
    assert np.array_equal(vibiso.assemble(written).stiffness, vibiso.assemble(expected).stiffness)
