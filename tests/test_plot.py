"""Figures (vibiso.plot, `vibiso plot`) and the Jupyter HTML: they show the engine's numbers.

Each plot test reads back what matplotlib holds (bar heights, line data) and
compares it, exactly, with the result the figure was drawn from.
"""

import html
import re
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from matplotlib.figure import Figure

import vibiso
from vibiso import notebook, plot
from vibiso.cli import main
from vibiso.errors import AnalysisError
from vibiso.notebook import frf_html, modes_html, system_html, transmitted_html

ROOT = Path(__file__).resolve().parents[1]
SINGLE = str(ROOT / "examples" / "paper_single_stage.toml")
TWO_STAGE = str(ROOT / "examples" / "paper_two_stage.toml")
SIGNATURES = {"png": b"\x89PNG\r\n\x1a\n", "pdf": b"%PDF-", "svg": b"<?xml"}


def _heights(container) -> np.ndarray:
    return np.array([bar.get_height() for bar in container])


@pytest.fixture(scope="module")
def two_stage_modes(two_stage):
    return vibiso.solve_modes(two_stage)


# --- plot_modes, plot_mode_grid ---------------------------------------------------------

def test_plot_modes_one_mode_draws_its_shape_column(single_stage):
    modes = vibiso.solve_modes(single_stage)
    ax = plot.plot_modes(modes, mode=2)
    (bars,) = ax.containers
    assert np.array_equal(_heights(bars), modes.shapes[:, 2])
    assert [t.get_text() for t in ax.get_xticklabels()] == ["x", "y", "z", "rx", "ry", "rz"]
    assert ax.get_title().startswith(f"mode 3: {modes.frequencies_hz[2]:.2f} Hz\n")


def test_plot_modes_default_groups_the_lowest_six(two_stage_modes):
    ax = plot.plot_modes(two_stage_modes)
    assert len(ax.containers) == 6
    for k, bars in enumerate(ax.containers):
        # 42 DOF: the intermediate masses are left out, the machine's six DOFs remain.
        assert np.array_equal(_heights(bars), two_stage_modes.shapes[:6, k])
    assert ax.get_legend().get_texts()[0].get_text() == "mode 1: 3.46 Hz"


def test_plot_modes_on_given_axes_and_chosen_dofs(two_stage_modes):
    ax = Figure().add_subplot()
    dofs = ["I3.mass.z", "machine.rx"]
    assert plot.plot_modes(two_stage_modes, ax=ax, mode=[6, 7], dofs=dofs) is ax
    rows = [two_stage_modes.dof_labels.index(d) for d in dofs]
    for k, bars in zip([6, 7], ax.containers):
        assert np.array_equal(_heights(bars), two_stage_modes.shapes[rows, k])
    assert [t.get_text() for t in ax.get_xticklabels()] == dofs


def test_plot_mode_grid_small_multiples(two_stage_modes):
    fig = plot.plot_mode_grid(two_stage_modes)
    assert len(fig.axes) == plot.MAX_GRID_MODES == 12
    for k, ax in enumerate(fig.axes):
        assert np.array_equal(_heights(ax.containers[0]), two_stage_modes.shapes[:6, k])
        assert ax.get_title() == f"mode {k + 1}: {two_stage_modes.frequencies_hz[k]:.2f} Hz"
    assert fig.axes[0].get_title() == "mode 1: 3.46 Hz"


def test_plot_mode_grid_chosen_modes_all_dofs(rafted):
    modes = vibiso.solve_modes(rafted)  # 12 DOF: every DOF is drawn
    fig = plot.plot_mode_grid(modes, modes_to_show=[11, 0, 4, 5])
    assert len(fig.axes) == 4  # a 2 x 3 grid with the two spare cells removed
    for k, ax in zip([11, 0, 4, 5], fig.axes):
        assert np.array_equal(_heights(ax.containers[0]), modes.shapes[:, k])
    assert [t.get_text() for t in fig.axes[0].get_xticklabels()] == list(modes.dof_labels)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"mode": 42}, r"mode 42 does not exist: modes are numbered 0 to 41"),
    ({"mode": []}, r"at least one mode"),
    ({"dofs": ["machine.zz"]}, r'unknown DOF "machine\.zz" \(did you mean "machine\.z"\?\)'),
])
def test_plot_modes_bad_arguments(two_stage_modes, kwargs, message):
    with pytest.raises(AnalysisError, match=message):
        plot.plot_modes(two_stage_modes, **kwargs)


# --- plot_frf, plot_transmitted ---------------------------------------------------------

def test_plot_frf_lines_are_the_engine_db(two_stage):
    f = np.geomspace(1, 100, 50)
    result = vibiso.frf(two_stage, f, ["machine.Fz", "machine.Mx"], ["machine.z", "I1.mass.y"],
                           kind="mobility")
    ax = plot.plot_frf(result, forcing_hz=[25.0])
    assert ax.get_xscale() == "log"
    curves = ax.lines[:4]
    assert [line.get_label() for line in curves] == [
        "machine.z / machine.Fz", "machine.z / machine.Mx",
        "I1.mass.y / machine.Fz", "I1.mass.y / machine.Mx"]
    for line, (o, i) in zip(curves, [(0, 0), (0, 1), (1, 0), (1, 1)]):
        assert np.array_equal(line.get_xdata(), f)
        assert np.array_equal(line.get_ydata(), 20 * np.log10(np.abs(result.values[:, o, i])))
    assert list(ax.lines[4].get_xdata()) == [25.0, 25.0]


def test_plot_transmitted_is_the_summed_magnitude_in_db(single_stage):
    f = np.geomspace(1, 200, 60)
    # the direct solver keeps the symmetry's zeros exact (other paths leave 1e-17)
    result = vibiso.transmitted_forces(single_stage, f, "machine.Mx", method="direct")
    ax = plot.plot_transmitted(result, forcing_hz=(12.5, 50))
    curve, *marks = ax.lines
    assert np.array_equal(curve.get_xdata(), f)
    assert np.array_equal(curve.get_ydata(), 20 * np.log10(result.summed_magnitude("Fz")))
    assert [list(m.get_xdata()) for m in marks] == [[12.5, 12.5], [50.0, 50.0]]
    assert all(m.get_linestyle() == "--" for m in marks)
    assert ax.get_xscale() == "log" and "dB re 1 N" in ax.get_ylabel()
    ax = plot.plot_transmitted(result, ax=Figure().add_subplot(), component="Mx")
    assert np.array_equal(ax.lines[0].get_ydata(), 20 * np.log10(result.summed_magnitude("Mx")))
    assert "dB re 1 N m" in ax.get_ylabel()
    # The symmetric layout puts no My on the foundation: exact zeros are -inf, left
    # out of the curve, without a warning.
    assert not result.summed_magnitude("My").any()
    ax = plot.plot_transmitted(result, component="My")
    assert np.all(ax.lines[0].get_ydata() == -np.inf)
    with pytest.raises(AnalysisError, match=r'unknown component "Fzz"'):
        plot.plot_transmitted(result, component="Fzz")


def test_plot_module_and_modes_command_do_not_import_matplotlib():
    code = ("import sys, vibiso.plot, vibiso.cli; assert vibiso.cli.main(['modes', sys.argv[1]]) "
            "== 0; assert 'matplotlib' not in sys.modules, 'matplotlib was imported'")
    run = subprocess.run([sys.executable, "-c", code, SINGLE], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr


# --- vibiso plot -------------------------------------------------------------------------

@pytest.mark.parametrize(("argv", "ext"), [
    (["--what", "modes"], "png"),
    (["--what", "modes", "--mode", "2", "--output", "machine.z"], "pdf"),
    (["--what", "frf", "--freq", "1:100:20", "--log", "--kind", "accelerance"], "svg"),
    (["--what", "transmitted", "--input", "machine.Mx", "--freq", "1:100:20"], "png"),
])
def test_cli_writes_the_figure(tmp_path, capsys, argv, ext):
    out = tmp_path / f"fig.{ext}"
    assert main(["plot", SINGLE, *argv, "-o", str(out)]) == 0
    assert capsys.readouterr() == ("", "")
    data = out.read_bytes()
    assert data.startswith(SIGNATURES[ext]) and len(data) > 1000
    if ext == "svg":
        assert b"<svg" in data


def test_cli_defaults_draw_the_engine_numbers(tmp_path, monkeypatch, single_stage):
    """What `vibiso plot` hands the plot functions (drawing is tested above, so skipped here)."""
    drawn = {}

    def spy(name):
        def record(result, **options):
            drawn[name] = result
            return SimpleNamespace(figure=SimpleNamespace(savefig=lambda path: None))
        monkeypatch.setattr(plot, name, record)

    spy("plot_frf")
    spy("plot_transmitted")
    assert main(["plot", SINGLE, "--what", "transmitted", "-o", str(tmp_path / "t.svg")]) == 0
    assert main(["plot", SINGLE, "--what", "frf", "-o", str(tmp_path / "f.svg")]) == 0
    # modes 5.03 ... 20.08 Hz: a decade below is 0.5 Hz, three times above 60 Hz, so
    # the whole decades 0.1 to 100 Hz at 200 points a decade
    expected_grid = np.logspace(-1, 2, 601)
    forces, response = drawn["plot_transmitted"], drawn["plot_frf"]
    assert np.array_equal(forces.frequencies_hz, expected_grid)
    assert forces.excitation == {"machine.Fz": 1.0}
    np.testing.assert_array_equal(
        forces.values, vibiso.transmitted_forces(single_stage, expected_grid, "machine.Fz").values)
    assert (response.inputs, response.outputs, response.kind) == (
        ("machine.Fz",), ("machine.z",), "receptance")
    np.testing.assert_array_equal(
        response.values, vibiso.frf(single_stage, expected_grid, ["machine.Fz"],
                                    ["machine.z"]).values)


@pytest.mark.parametrize(("argv", "message"), [
    (["--what", "modes", "-o", "fig.jpg"],
     r'-o: cannot tell the figure format from "fig\.jpg"; .*\.png, \.svg, \.pdf'),
    (["--what", "modes", "-o", "fig"], r"must end in \.png, \.svg, \.pdf"),
    (["--what", "modes", "--freq", "1:2:3", "-o", "fig.png"],
     r"--freq: not used with --what modes"),
    (["--what", "transmitted", "--mode", "1", "-o", "fig.png"],
     r"--mode: not used with --what transmitted"),
    (["--what", "modes", "--mode", "7", "-o", "fig.png"], r"--mode: the model has modes 1 to 6"),
    (["--what", "frf", "--input", "machine.Fq", "-o", "fig.png"],
     r'unknown input "machine\.Fq" \(did you mean "machine\.Fz"\?\)'),
    (["--what", "frf", "--freq", "1:2", "-o", "fig.png"], r"--freq: expected START:STOP:N"),
])
def test_cli_bad_input_is_one_message_and_exit_1(tmp_path, monkeypatch, capsys, argv, message):
    monkeypatch.chdir(tmp_path)
    assert main(["plot", SINGLE, *argv]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vibiso: error: ")
    assert re.search(message, lines[0])
    assert list(tmp_path.iterdir()) == []


# --- the notebook's HTML ---------------------------------------------------------------

class _Formatter:
    """IPython's HTML formatter, as far as vibiso.notebook uses it."""

    def __init__(self):
        self.deferred = {}

    def for_type_by_name(self, module, name, func):
        self.deferred[(module, name)] = func

    def pop(self, key, default=None):
        return self.deferred.pop(tuple(key.rsplit(".", 1)), default)

    def __call__(self, value):
        for cls in type(value).__mro__:
            if (cls.__module__, cls.__name__) in self.deferred:
                return self.deferred[(cls.__module__, cls.__name__)](value)
        return None


def test_the_extension_registers_the_html_display(two_stage, two_stage_modes):
    formatter = _Formatter()
    shell = SimpleNamespace(display_formatter=SimpleNamespace(
        formatters={"text/html": formatter}))
    notebook.load_ipython_extension(shell)
    assert formatter(two_stage) == system_html(two_stage)
    assert formatter(two_stage_modes) == modes_html(two_stage_modes)
    f = [1.0, 2.0]
    result = vibiso.frf(two_stage, f, ["machine.Fz"], ["machine.z"])
    forces = vibiso.transmitted_forces(two_stage, f, "machine.Fz")
    assert formatter(result) == frf_html(result)
    assert formatter(forces) == transmitted_html(forces)
    assert formatter(object()) is None
    notebook.unload_ipython_extension(shell)
    assert formatter.deferred == {}


def test_results_know_nothing_of_notebooks(two_stage, two_stage_modes):
    """The display is registered from above (notebook.py), not drawn from below."""
    for value in (two_stage, two_stage_modes):
        assert not hasattr(value, "_repr_html_")



def test_system_html(two_stage):
    text = system_html(two_stage)
    for name in ("machine", "I1.mass", "I6.lower", "machine \N{RIGHTWARDS ARROW} I1.mass",
                 "I1.mass \N{RIGHTWARDS ARROW} ground", "paper two-stage example", "42 DOF",
                 "[1e+07, 2e+06, 2.5e+06, 3e+06, 4e+06, 5e+06]"):
        assert html.escape(name) in text
    assert text.count("<tr>") == 1 + 7 + 1 + 12  # two header rows, 7 bodies, 12 isolators


def _rows(text: str) -> list[list[str]]:
    """The data cells of each table row in ``text``, unescaped."""
    return [[html.unescape(c) for c in re.findall(r"<td[^>]*>(.*?)</td>", row)]
            for row in re.findall(r"<tr>(.*?)</tr>", text) if "<td" in row]


def test_modes_html_has_table6(two_stage_modes):
    rows = _rows(modes_html(two_stage_modes))
    assert len(rows) == 42
    assert [row[1] for row in rows[:6]] == ["3.46", "4.93", "7.55", "9.96", "10.90", "10.97"]
    assert rows[0][0] == "1" and rows[0][3] == two_stage_modes.descriptions[0]
    assert rows[0][2].startswith("machine.x ") and rows[0][2].endswith("%")


def test_response_html_summaries(two_stage):
    f = np.geomspace(1, 50, 40)
    result = vibiso.frf(two_stage, f, ["machine.Fz"], ["machine.z", "machine.y"])
    text = frf_html(result)
    magnitude = np.abs(result.select("machine.z", "machine.Fz"))
    peak = int(np.argmax(magnitude))
    assert "receptance" in text and "40 frequencies, 1 to 50 Hz" in text
    assert ["machine.z", "machine.Fz", f"{magnitude[peak]:.4g}", f"{f[peak]:.4g}"] in _rows(text)
    forces = vibiso.transmitted_forces(two_stage, f, {"machine.Fz": 1.0, "machine.Mx": 0.5})
    text = transmitted_html(forces)
    summed = forces.summed_magnitude("Fz")
    assert "6 grounded isolators" in text and "I6.lower" in text
    assert html.escape("machine.Mx \N{MULTIPLICATION SIGN} 0.5") in text
    assert ["Fz", f"{summed.max():.4g}", f"{f[np.argmax(summed)]:.4g}"] in _rows(text)


def test_html_escapes_names():
    body = vibiso.RigidBody(name="<b>&", mass=2.0, inertia=[1.0, 1.0, 1.0])
    mount = vibiso.Isolator(name='<script>"', body_a="<b>&", point_a=[0, 0, 0],
                            stiffness=[1e4] * 6)
    system = vibiso.System(bodies=[body], isolators=[mount], name="a < b")
    modes = vibiso.solve_modes(system)
    result = vibiso.frf(system, [1.0, 2.0], ["<b>&.Fz"], ["<b>&.z"])
    forces = vibiso.transmitted_forces(system, [1.0, 2.0], "<b>&.Fz")
    for text in (system_html(system), modes_html(modes), frf_html(result),
                 transmitted_html(forces)):
        assert "<b>&" not in text and "<script>" not in text
        assert "&lt;b&gt;&amp;" in text
    assert "&lt;script&gt;&quot;" in system_html(system)
    assert "a &lt; b" in system_html(system)
