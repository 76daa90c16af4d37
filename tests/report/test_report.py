"""The HTML report draws the engine's numbers and holds everything it claims."""

import hashlib
import json
import re

import numpy as np
import pytest

import vibiso
from tests.conftest import EXAMPLES
from vibiso.report import collect, render_report
from vibiso.report.figures import box_size, db

pytestmark = pytest.mark.slow


def _embedded(html: str, element: str) -> dict:
    text = re.search(rf'<script id="{element}" type="application/json">(.*?)</script>', html,
                     flags=re.S).group(1)
    return json.loads(text)


@pytest.fixture(scope="module", params=["single_stage", "two_stage", "rafted"])
def report(request):
    path = EXAMPLES / f"paper_{request.param}.toml"
    system = vibiso.load(path)
    data = collect(system, source=path)
    return path, system, data, render_report(data)


def test_curves_are_the_api_numbers_to_the_last_digit(report):
    _, system, data, html = report
    figures = _embedded(html, "figures-data")
    f = data.frequencies_hz
    assert _embedded(html, "grid-data") == f.tolist()  # the x of every curve (meta.x "grid")
    loads = [f"{b}.{n}" for b in data.main_bodies for n in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")]
    dofs = [f"{b}.{d}" for b in data.main_bodies for d in ("x", "y", "z", "rx", "ry", "rz")]
    frf = vibiso.frf(system, f, loads, dofs)  # the call the report documents: every load, every DOF
    seen = 0
    for fig in figures.values():
        for trace in fig["data"]:
            meta = trace.get("meta", {})
            if "component" in meta:
                api = vibiso.transmitted_forces(system, f, meta["input"]).summed_magnitude(
                    meta["component"])
            elif "output" in meta:
                api = np.abs(frf.select(meta["output"], meta["input"]))
            else:
                continue
            assert "x" not in trace and meta["x"] == "grid"
            assert trace["y"] == db(api)
            seen += 1
    assert seen >= 6 + 12  # six FRFs, and two or three components for six loads


def test_paper_figures_9_and_10_are_drawn(report):
    _, _, _, html = report
    traces = [t for fig in _embedded(html, "figures-data").values() for t in fig["data"]]
    drawn = {(t["meta"]["input"], t["meta"]["component"]) for t in traces
             if "component" in t.get("meta", {})}
    assert ("machine.Fz", "Fz") in drawn and ("machine.Mx", "Fz") in drawn


def test_header_traces_the_input(report):
    path, _, _, html = report
    assert f"vibiso {vibiso.__version__}" in html
    assert path.name in html
    assert hashlib.sha256(path.read_bytes()).hexdigest() in html


def test_works_offline(report):
    _, _, _, html = report
    assert not re.search(r"<script[^>]+src=", html)
    assert not re.search(r"<link[^>]+href=", html)
    assert "Plotly.newPlot" in html


def test_modal_table_and_energy_matrices(report):
    _, system, data, html = report
    for f in data.modes.frequencies_hz:
        assert f"<td>{f:.2f}</td>" in html
    for text in data.modes.descriptions:
        assert text in html
    figures = _embedded(html, "figures-data")
    strain = figures["fig-strain"]["data"][0]
    shares = np.array(strain["customdata"])
    np.testing.assert_array_equal(shares, data.strain_energy)  # hover: the mode's shares
    assert np.allclose(shares.sum(axis=0), 1.0)  # energy is conserved over the isolators
    # colour: each mode relative to its own largest share (stated on the page)
    np.testing.assert_allclose(np.array(strain["z"]), shares / shares.max(axis=0), rtol=1e-15)
    assert "relative to its own largest share" in html
    energy = np.array(figures["fig-energy"]["data"][0]["z"])
    assert energy.shape == (system.ndof, len(data.modes))
    np.testing.assert_array_equal(energy, np.clip(data.modes.kinetic_energy, 0, None))


def test_three_d_view_boxes_are_the_paper_blocks(report):
    _, system, _, html = report
    geometry = _embedded(html, "view3d-data")
    machine = geometry["bodies"][0]
    vertices = np.array(machine["vertices"])
    np.testing.assert_allclose(np.ptp(vertices, axis=0), [2.0, 1.0, 1.5], rtol=1e-9)
    assert len(geometry["motions"]) == system.ndof
    assert len(geometry["isolators"]) == len(system.isolators)


def test_box_size_inverts_the_block_inertia():
    m, a, b, c = 7.0, 0.9, 0.4, 0.25
    inertia = np.diag([m * (b * b + c * c), m * (a * a + c * c), m * (a * a + b * b)]) / 12
    edges, _ = box_size(m, inertia)
    np.testing.assert_allclose(sorted(edges), sorted([a, b, c]), rtol=1e-12)


def test_static_flags_and_forcing_warnings_reach_the_page(two_stage):
    rated = [vibiso.Isolator(i.name, i.body_a, i.point_a, i.stiffness, body_b=i.body_b,
                             point_b=i.point_b, axes=i.axes, rated_load=2e4)
             for i in two_stage.isolators]
    forcing = [vibiso.Forcing("shaft", 8.0, "machine.Fz", amplitude=500.0)]
    system = vibiso.System(two_stage.bodies, tuple(rated), name="rated <two-stage> & co",
                           forcing=forcing)
    html = render_report(collect(system))
    # the lower springs carry the machine and their intermediate masses: > 20 kN
    flagged = vibiso.solve_static(system)[0].flagged
    assert [iso.name for iso in flagged] == [f"I{n}.lower" for n in range(1, 7)]
    assert "6 of 12 isolators flagged" in html
    assert html.count('<tr class="flagged">') == 6 + 1  # and the forcing row with a warning
    assert flagged[0].flags[0].replace(">", "&gt;") in html
    assert "shaft at 8 Hz is near mode 3 at 7.548 Hz" in html
    assert "rated &lt;two-stage&gt; &amp; co" in html     # names are escaped
    assert "(in memory)" in html


def test_hostile_names_are_escaped_in_the_page_and_every_json_block():
    from tests.hostile import NAMES, hostile_model

    html = render_report(collect(vibiso.load(hostile_model())))
    for name in NAMES:
        assert name not in html, name
    blocks = re.findall(r'<script id="([\w-]+)" type="application/json">(.*?)</script>', html,
                        flags=re.S)
    assert [element for element, _ in blocks] == ["view3d-data", "figures-data", "grid-data"]
    for _, block in blocks:
        assert "<" not in block and ">" not in block
    geometry = _embedded(html, "view3d-data")
    assert [b["name"] for b in geometry["bodies"]] == [NAMES[0], NAMES[1]]  # JSON keeps them
    figures = _embedded(html, "figures-data")
    rows = figures["fig-strain"]["data"][0]["y"]
    assert rows[0] == "&lt;a href=\"https://example.com/\"&gt;U1&lt;/a&gt;"  # plotly: text


def test_an_analysis_section_reaches_the_page_with_its_figure(monkeypatch, two_stage):
    """A module listed in SECTIONS adds its heading, link, escaped body and figure; one that
    returns None adds nothing."""
    from vibiso.report import data as report_data
    from vibiso.report.section import Section

    def extra(system, plan):
        return Section(id="extra", title="Extra <check>", html="<p>body &amp; more</p>"
                       '<div class="figure" id="fig-extra"></div>',
                       figures={"fig-extra": {"data": [{"x": [1, 2], "y": [3, 4]}], "layout": {}}})

    monkeypatch.setattr(report_data, "SECTIONS", (extra, lambda system, plan: None))
    page = render_report(collect(two_stage))
    assert '<section id="extra">' in page and page.count("<section") == 7
    assert '<a href="#extra">Extra &lt;check&gt;</a>' in page
    assert "<p>body &amp; more</p>" in page
    figures = json.loads(re.search(r'<script id="figures-data" type="application/json">(.*?)'
                                   "</script>", page, re.S).group(1))
    assert figures["fig-extra"]["data"][0]["y"] == [3, 4]


# --- a report that scales -------------------------------------------------------------

def _many_mounts(count: int = 61) -> vibiso.System:
    """A 5 t machine on ``count`` two-stage mounts in a ring (6 + 6 count DOF): more modes,
    bodies and isolators than the page shows one by one.  The intermediate masses differ
    a little, so that their modes are distinct (tests/test_sparse_modes.py has the
    61-fold repeated case)."""
    machine = vibiso.RigidBody("machine", 5000.0, [1500.0, 2000.0, 2500.0], [0, 0, 0.5])
    bodies, springs = [machine], []
    k = 5000 * 9.81 / count / 0.004
    for n in range(count):
        angle = 2 * np.pi * n / count
        mass, upper, lower = vibiso.two_stage_isolator(
            f"I{n + 1}", "machine", [np.cos(angle), 0.6 * np.sin(angle), 0.0],
            [k, k / 3, k / 3, 1e3, 1e3, 1e3], mass=15.0 + 0.2 * n, inertia=[0.1, 0.1, 0.15],
            loss_factor=0.1)
        bodies.append(mass)
        springs += [upper, lower]
    return vibiso.System(tuple(bodies), tuple(springs), name="ring")


@pytest.fixture(scope="module")
def ring():
    system = _many_mounts()
    data = collect(system)
    return system, data, render_report(data)


def test_a_large_model_carries_the_default_modes_and_says_what_is_left_out(ring):
    system, data, html = ring
    assert system.ndof == 372 and len(data.modes) == 30  # six per ordinary body, at least 30
    dense = np.linalg.eigvalsh(np.linalg.solve(np.linalg.cholesky(vibiso.assemble(system).mass),
                                               np.linalg.solve(np.linalg.cholesky(
                                                   vibiso.assemble(system).mass),
                                                   vibiso.assemble(system).stiffness).T))
    np.testing.assert_allclose(data.modes.frequencies_hz,  # the lowest 30, by a second solver
                               np.sqrt(np.clip(dense[:30], 0, None)) / (2 * np.pi), rtol=1e-7)
    geometry = _embedded(html, "view3d-data")
    assert len(geometry["motions"]) == 30 and len(geometry["labels"]) == 30
    assert html.count('<tr><td>30</td>') == 1 and '<tr><td>31</td>' not in html
    assert "Modes: 30 of the model's 372 are shown (the lowest 30" in html
    assert "vibiso report --max-modes N" in html and "--max-frequency HZ" in html
    assert "sum over the 30 modes shown" in html


def test_a_large_model_summarises_intermediate_masses_and_mounts_by_group(ring):
    system, data, html = ring
    figures = _embedded(html, "figures-data")
    bars = figures["fig-bars"]["data"][0]
    # the machine's six components, then the 61 masses as one group, rms per direction
    assert bars["x"][:6] == [f"machine.{d}" for d in ("x", "y", "z", "rx", "ry", "rz")]
    assert bars["x"][6:] == [f"machine to ground mounts (61) {d}"
                             for d in ("x", "y", "z", "rx", "ry", "rz")]
    masses = [b.name for b in system.bodies[1:]]
    first = np.array([data.modes.shape(0, name) for name in masses])
    np.testing.assert_allclose(bars["y"][6:], np.sqrt((first ** 2).mean(axis=0)), rtol=1e-12)
    np.testing.assert_allclose(bars["y"][:6], data.modes.shape(0, "machine"), rtol=1e-12)
    energy = figures["fig-energy"]["data"][0]
    assert energy["y"] == ["machine", "machine to ground mounts (61 masses)"]
    np.testing.assert_allclose(np.array(energy["z"]).sum(axis=0), 1.0, rtol=1e-12)
    strain = figures["fig-strain"]["data"][0]
    assert strain["y"] == ["machine to ground mounts, upper (61)",
                           "machine to ground mounts, lower (61)"]
    shares = np.array(strain["customdata"])
    upper = data.strain_energy[0::2].sum(axis=0)  # springs alternate upper, lower
    np.testing.assert_allclose(shares[0], upper, rtol=1e-12)
    np.testing.assert_allclose(shares.sum(axis=0), 1.0, rtol=1e-12)
    assert "Isolators are grouped by the bodies they join" in html


@pytest.mark.parametrize("options, count", [({"max_modes": 5}, 5),
                                             ({"max_frequency_hz": 12.0}, None)])
def test_the_mode_limits_are_options(options, count):
    system = _many_mounts(8)  # 54 DOF: every mode by default
    full = vibiso.solve_modes(system)
    assert len(collect(system).modes) == 54 and collect(system).left_out == ()
    data = collect(system, **options)
    expected = count if count else int((full.frequencies_hz <= 12.0).sum())
    assert 0 < expected < 54 and len(data.modes) == expected
    np.testing.assert_allclose(data.modes.frequencies_hz, full.frequencies_hz[:expected],
                               rtol=1e-9)
    html = render_report(data)
    assert f"{expected} of the model" in html
    if count is None:
        assert "up to 12 Hz" in html


def test_bad_mode_limits_name_the_option(two_stage):
    from vibiso import AnalysisError, ModelError

    with pytest.raises(ModelError, match=r"^max_modes: expected a whole number of modes >= 1, "
                       r"got 0$"):
        collect(two_stage, max_modes=0)
    with pytest.raises(ModelError, match=r"^max_frequency_hz: must be > 0, got -1$"):
        collect(two_stage, max_frequency_hz=-1)
    with pytest.raises(AnalysisError, match=r"^no mode is at or below max_frequency_hz = 0\.1 "
                       r"Hz; give a higher one$"):
        collect(two_stage, max_frequency_hz=0.1)


def test_cli_report_takes_the_mode_limits(tmp_path, capsys):
    from vibiso.cli import main

    out = tmp_path / "r.html"
    assert main(["report", str(EXAMPLES / "paper_two_stage.toml"), "-o", str(out),
                 "--max-modes", "4"]) == 0
    assert len(_embedded(out.read_text(encoding="utf-8"), "view3d-data")["motions"]) == 4
    assert main(["report", str(EXAMPLES / "paper_two_stage.toml"), "-o", str(out),
                 "--max-modes", "0"]) == 1
    assert "--max-modes: expected a whole number of modes >= 1, got 0" in capsys.readouterr().err
    assert main(["report", str(EXAMPLES / "paper_two_stage.toml"), "-o", str(out),
                 "--max-frequency", "0.1"]) == 1
    assert "--max-frequency: no mode is at or below" in capsys.readouterr().err


def test_the_response_step_is_one_solve_with_one_table_warning(monkeypatch, two_stage):
    """Every unit load of every body in one call of the dispatch (not one per load), and
    a frequency table's warning once for the whole report."""
    from vibiso.engine import solvers

    calls = []
    solve = solvers.solve

    def counting(system, freq, loads, observe, *args, **kw):
        calls.append(np.shape(loads)[-1])
        return solve(system, freq, loads, observe, *args, **kw)

    monkeypatch.setattr(solvers, "solve", counting)
    collect(two_stage)
    assert calls == [6]
    table = vibiso.FrequencyTable([5.0, 10.0], [1.0, 1.2], [0.1, 0.1])
    import dataclasses
    tabled = dataclasses.replace(two_stage, isolators=tuple(
        dataclasses.replace(iso, table=table) for iso in two_stage.isolators))
    calls.clear()
    with pytest.warns(vibiso.FrequencyTableWarning) as record:
        collect(tabled)
    assert len(record) == 1 and calls == [6]


# --- the display list (issue 13) ------------------------------------------------------

def test_display_numbers_and_words(single_stage, two_stage):
    one = render_report(collect(single_stage))
    summary = re.search(r'<section id="model">\s*<h2>Model</h2>\s*<p>(.*?)</p>', one, re.S)
    assert summary.group(1).startswith("1 body, 6 isolator springs, 6 degrees of freedom;")
    two = render_report(collect(two_stage))
    assert "7 bodies (6 of them intermediate masses" in two
    for html in (one, two):
        assert ">-0<" not in html  # zero products of inertia are 0, not -0
        # one header cell per effective-mass column, over the cells they name
        assert "<th>x</th><th>y</th><th>z</th><th>rx</th><th>ry</th><th>rz</th>" in html
    body = re.search(r"<tr><td class=\"text\">machine</td>(.*?)</tr>", two).group(1)
    assert body.count("<td>0</td>") >= 3  # Ixy, Iyz, Ixz


def test_a_model_of_many_bodies_keeps_every_figure_bounded(monkeypatch):
    """70 blocks, each on its own mount of one of two types: the kinetic-energy map keeps
    the 59 bodies with the largest share and sums the rest into one row, the strain map
    groups the mounts by type, the mode shapes keep the 60 most moving bodies, the
    responses the heaviest bodies, and the 3D view its strut limit; the page says so."""
    from vibiso.report import data as report_data
    from vibiso.report import figures

    bodies, mounts = [], []
    for n in range(70):
        mass = 1000.0 + 10 * n
        bodies.append(vibiso.RigidBody(f"B{n}", mass, [mass / 6] * 3, [2.0 * n, 0, 0]))
        k = (4e5, 6e5)[n % 2]  # two mount types; the masses differ, so do the frequencies
        mounts.append(vibiso.Isolator(f"K{n}", f"B{n}", [2.0 * n, 0.1, -0.5],
                                      [k, 0.7 * k, 0.4 * k, 0.2 * k, 0.3 * k, 0.1 * k],
                                      loss_factor=0.05))
    system = vibiso.System(tuple(bodies), tuple(mounts), name="row of blocks")
    monkeypatch.setattr(report_data, "STRUTS", 50)
    monkeypatch.setattr(figures, "STRUTS", 50)
    monkeypatch.setattr(report_data, "RESPONSE_BODIES", 3)
    data = collect(system, max_modes=40, frequencies_hz=np.geomspace(1.0, 30.0, 40))
    assert len(data.modes) == 40
    assert data.response_bodies == ("B67", "B68", "B69")
    html = render_report(data)
    figs = _embedded(html, "figures-data")
    energy = figs["fig-energy"]["data"][0]
    assert len(energy["y"]) == 60 and energy["y"][-1] == "the other 11 bodies"
    np.testing.assert_allclose(np.array(energy["z"]).sum(axis=0), 1.0, rtol=1e-12)
    strain = figs["fig-strain"]["data"][0]
    assert strain["y"] == ["type 1: k_p 4e+05 N/m (35)", "type 2: k_p 6e+05 N/m (35)"]
    shares = np.array(strain["customdata"])
    np.testing.assert_allclose(shares[0], data.strain_energy[0::2].sum(axis=0), rtol=1e-12)
    np.testing.assert_allclose(shares.sum(axis=0), 1.0, rtol=1e-12)  # nothing lost
    assert len(figs["fig-bars"]["data"][0]["x"]) == 6 * 60
    assert sum(key.startswith("fig-frf-") for key in figs) == 3
    assert len(_embedded(html, "view3d-data")["isolators"]) == 50
    assert "the 3 heaviest of the 70 bodies" in html
    assert "3D view: 50 of the 70 isolators are drawn" in html


def test_the_batched_forces_on_the_foundation_are_transmitted_summary(report):
    """One solve for every load gives what `transmitted_summary` gives load by load: the
    summed magnitudes to the last digit, the resultants to rounding."""
    _, system, data, _ = report
    assert len(data.transmitted) == 6 * len(data.main_bodies)
    for label, summary in data.transmitted.items():
        api = vibiso.transmitted_summary(system, data.frequencies_hz, label)
        np.testing.assert_array_equal(summary.summed_magnitude, api.summed_magnitude)
        np.testing.assert_allclose(summary.resultant, api.resultant, rtol=0,
                                   atol=1e-12 * np.abs(api.resultant).max())
        assert summary.isolators == api.isolators and summary.method == api.method
