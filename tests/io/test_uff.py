"""Universal-file export (vibiso.io.uff): what pyuff reads back is the API's arrays.

The type-58 records are binary 58b, double precision with the abscissa stored,
so frequencies and complex values must come back to the last bit
(``np.array_equal``).  The type-55 records are ASCII in the format's fixed
E13.5 fields (6 significant digits), so mode shapes and frequencies must come
back to half a unit in the 6th digit, a relative 5e-6; the node coordinates
(type 2411, 17 digits) to the last bit.  The node and direction numbering is re-derived here from
docs/uff.md's rule (body k is node k, the foundation the next one; x .. rz
and Fx .. Mz are directions 1 .. 6), not taken from the writer.
"""

import sys

import numpy as np
import pytest

import vibiso
from tests.conftest import EXAMPLES
from vibiso import cli
from vibiso.errors import AnalysisError, ModelError
from vibiso.io.uff import KINDS, uff_nodes, write_uff

pyuff = pytest.importorskip("pyuff", reason="pyuff (the uff extra) is not installed")

DOFS = ("x", "y", "z", "rx", "ry", "rz")
LOADS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
#: Half a unit in the last of E13.5's 6 significant digits, relative.
E13_5 = 5e-6
#: UFF 58 specific data types: displacement, velocity, acceleration, excitation force, frequency.
SPECIFIC = {"receptance": 8, "mobility": 11, "accelerance": 12, "transmissibility": 12}


def _read(path):
    sets = pyuff.UFF(str(path)).read_sets()
    return [sets] if isinstance(sets, dict) else sets


def _labels(system, dset):
    """(output, input) of a type-58 record, from its nodes and directions by docs/uff.md."""
    names = [b.name for b in system.bodies] + ["ground"]
    output = f"{names[dset['rsp_node'] - 1]}.{DOFS[dset['rsp_dir'] - 1]}"
    ref = names[dset["ref_node"] - 1]
    input = f"{ref}.{(DOFS if ref == 'ground' else LOADS)[dset['ref_dir'] - 1]}"
    return output, input


@pytest.fixture(scope="module")
def rafted_file(tmp_path_factory):
    system = vibiso.load(EXAMPLES / "paper_rafted.toml")
    freq = np.geomspace(0.5, 80.0, 97)
    path = tmp_path_factory.mktemp("uff") / "rafted.uff"
    inputs = ["machine.Fz", "machine.Mx", "raft.Fy", "ground.z", "ground.rx"]
    outputs = ["machine.z", "machine.rx", "raft.y", "raft.rz"]
    write_uff(system, path, freq, inputs, outputs, kinds=KINDS)
    return system, freq, inputs, outputs, _read(path)


@pytest.mark.parametrize("kind", ["receptance", "mobility", "accelerance"])
def test_frf_records_equal_the_api_to_the_last_bit(rafted_file, kind):
    system, freq, inputs, outputs, sets = rafted_file
    loads = [label for label in inputs if not label.startswith("ground.")]
    expected = vibiso.frf(system, freq, loads, outputs, kind=kind)
    records = [d for d in sets if d["type"] == 58 and d["ordinate_spec_data_type"]
               == SPECIFIC[kind] and d["func_type"] == 4]
    assert len(records) == len(loads) * len(outputs)
    seen = set()
    for dset in records:
        output, input = _labels(system, dset)
        seen.add((output, input))
        assert dset["id1"] == f"{output} / {input}"
        assert dset["id4"] == f"vibiso {vibiso.__version__}: {system.name}"
        assert dset["binary"] == 1 and dset["ord_data_type"] == 6  # complex double
        assert (dset["abscissa_spec_data_type"], dset["orddenom_spec_data_type"]) == (18, 13)
        assert dset["abscissa_spacing"] == 0 and dset["load_case_id"] == 0
        assert np.array_equal(dset["x"], freq)
        assert np.array_equal(dset["data"], expected.select(output, input))
    assert seen == {(o, i) for o in outputs for i in loads}


def test_transmissibility_records_equal_the_api_to_the_last_bit(rafted_file):
    system, freq, _, outputs, sets = rafted_file
    expected = vibiso.acceleration_transmissibility(system, freq)
    records = [d for d in sets if d["type"] == 58 and d["func_type"] == 5]
    assert len(records) == 2 * len(outputs)
    ground = len(system.bodies) + 1
    for dset in records:
        output, input = _labels(system, dset)
        assert dset["ref_node"] == ground and input in ("ground.z", "ground.rx")
        assert (dset["ordinate_spec_data_type"], dset["orddenom_spec_data_type"]) == (12, 12)
        assert np.array_equal(dset["x"], freq)
        assert np.array_equal(dset["data"], expected.motion(output, input, "acceleration"))


def test_transmissibility_is_one_where_the_bodies_ride_the_foundation(tmp_path, rafted):
    """Far below the first mode every body moves with the foundation: a unit vertical
    acceleration of the ground gives each body a unit vertical acceleration and no
    other motion (a closed form, not the API)."""
    path = tmp_path / "t.uff"
    freq = np.array([1e-4, 2e-4])
    write_uff(rafted, path, freq, ["ground.z"], [f"{b}.{d}" for b in ("machine", "raft")
                                                 for d in DOFS], kinds=["transmissibility"])
    for dset in (d for d in _read(path) if d["type"] == 58):
        output, _ = _labels(rafted, dset)
        expected = 1.0 if output.endswith(".z") else 0.0
        np.testing.assert_allclose(dset["data"], expected, atol=1e-6)


def test_mode_records_hold_the_modes_to_the_formats_precision(rafted_file):
    system, *_, sets = rafted_file
    modes = vibiso.solve_modes(system)
    records = [d for d in sets if d["type"] == 55]
    assert [d["mode_n"] for d in records] == list(range(1, len(modes) + 1))
    nbodies = len(system.bodies)
    shapes = np.zeros((6 * nbodies, len(records)))
    for k, dset in enumerate(records):
        assert (dset["model_type"], dset["analysis_type"], dset["data_ch"],
                dset["spec_data_type"], dset["data_type"], dset["n_data_per_node"]) == (
                    1, 2, 3, 8, 2, 6)
        assert dset["modal_m"] == 1.0
        assert list(dset["node_nums"]) == list(range(1, nbodies + 1))
        np.testing.assert_allclose(dset["freq"], modes.frequencies_hz[k], rtol=E13_5, atol=0)
        shapes[:, k] = np.column_stack([dset[f"r{j}"] for j in range(1, 7)]).ravel()
        assert dset["id2"] == modes.descriptions[k]
    np.testing.assert_allclose(shapes, modes.shapes, rtol=E13_5, atol=0)
    # the file's shapes are mass-normalised, as the modal mass 1 says (a property of the
    # model's mass matrix, to the precision the file keeps)
    mass = vibiso.assemble(system).mass
    np.testing.assert_allclose(shapes.T @ mass @ shapes, np.eye(len(records)), atol=1e-4)


def test_nodes_and_units_records(rafted_file):
    system, *_, sets = rafted_file
    (units,) = [d for d in sets if d["type"] == 164]
    assert units["units_code"] == 1 and units["length"] == units["force"] == 1.0
    (nodes,) = [d for d in sets if d["type"] == 2411]
    points = np.array([*(b.cog for b in system.bodies), np.zeros(3)])
    assert list(nodes["node_nums"]) == list(range(1, len(system.bodies) + 2))
    assert list(nodes["def_cs"]) == list(nodes["disp_cs"]) == [0] * len(points)
    # D25.16: 17 significant digits, which read back to the last bit
    assert np.array_equal(np.column_stack([nodes["x"], nodes["y"], nodes["z"]]), points)
    assert uff_nodes(system) == {"machine": 1, "raft": 2, "ground": 3}


def test_defaults_write_the_first_bodys_fz_to_every_main_dof(tmp_path, two_stage):
    """Two-stage model: the intermediate masses are left out of the default outputs; the
    default grid is 50 log points a decade."""
    path = tmp_path / "d.uff"
    write_uff(two_stage, path, kinds=["receptance"])
    records = [d for d in _read(path) if d["type"] == 58]
    main = [b.name for b in two_stage.bodies if b.intermediate_of is None]
    assert sorted(_labels(two_stage, d) for d in records) == sorted(
        (f"{b}.{d}", f"{two_stage.bodies[0].name}.Fz") for b in main for d in DOFS)
    decades = np.log10(records[0]["x"])
    np.testing.assert_allclose(np.diff(decades), 1 / 50)
    assert decades[0] == np.floor(decades[0]) and decades[-1] == np.ceil(decades[-1])


def test_modes_only_without_kinds(tmp_path, single_stage):
    path = tmp_path / "m.uff"
    write_uff(single_stage, path, nmodes=3)
    assert [d["type"] for d in _read(path)] == [164, 2411, 55, 55, 55]


def test_pyuff_still_refuses_to_write_function_type_5(tmp_path):
    """Why vibiso sets the transmissibility's function type itself: when this fails,
    pyuff writes type 5 and io/uff.py's _with_function_type can go."""
    dset = {"type": 58, "binary": 1, "func_type": 5, "rsp_node": 1, "rsp_dir": 3,
            "ref_node": 2, "ref_dir": 3, "abscissa_spacing": 0,
            "orddenom_spec_data_type": 12, "x": np.array([1.0, 2.0]),
            "data": np.array([1.0 + 0j, 2.0])}
    with pytest.raises(Exception, match="Error writing data-set #58"):
        pyuff.UFF(str(tmp_path / "p.uff")).write_sets(dset, mode="add")


def test_long_and_non_ascii_names_fit_the_fields(tmp_path):
    body = vibiso.RigidBody(name="Maschine-" + "ü" * 90, mass=100.0,
                            inertia=np.diag([10.0, 12.0, 14.0]))
    system = vibiso.single_stage(body, [[0.3, 0.2, -0.1], [-0.3, 0.2, -0.1], [0.3, -0.2, -0.1],
                                        [-0.3, -0.2, -0.1]], [1e5, 1e5, 2e5, 1e3, 1e3, 1e3],
                                 loss_factor=0.1)
    path = tmp_path / "n.uff"
    write_uff(system, path, [1.0, 2.0], kinds=["receptance"], outputs=[f"{body.name}.z"])
    (dset,) = [d for d in _read(path) if d["type"] == 58]
    assert len(dset["id1"]) == 80 and dset["id1"].startswith("Maschine-???")
    assert dset["id1"].endswith("...") and dset["rsp_ent_name"] == "Maschine-?"
    assert (dset["rsp_node"], dset["rsp_dir"], dset["ref_node"], dset["ref_dir"]) == (1, 3, 1, 3)


@pytest.mark.parametrize(("options", "message"), [
    ({"kinds": ["receptence"]}, 'unknown kind "receptence" \\(did you mean "receptance"\\?\\)'),
    ({"inputs": ["machine.Fz"]}, "frequencies_hz, inputs and outputs go with kinds"),
    ({"kinds": ["receptance"], "inputs": ["ground.z"]},
     'input "ground.z" is a unit foundation acceleration, which goes with kind '
     '"transmissibility"'),
    ({"kinds": ["transmissibility"], "inputs": ["machine.Fz"]},
     'input "machine.Fz": kind "transmissibility" takes the unit foundation accelerations'),
    ({"kinds": ["mobility", "transmissibility"], "inputs": ["ground.z"]},
     "the kinds mobility need a load among the inputs"),
    ({"kinds": ["transmissibility"], "inputs": ["ground.zz"]},
     'unknown ground input "ground.zz" \\(did you mean "ground.z"\\?\\)'),
    ({"kinds": ["receptance"], "frequencies_hz": [3.0]},
     "a type-58 record needs at least 2 frequencies in increasing order, got 1"),
    ({"kinds": ["receptance"], "frequencies_hz": [3.0, 2.0]}, "with a repeat or a step back"),
    ({"kinds": ["transmissibility"], "frequencies_hz": [0.0, 2.0]},
     "a transmissibility needs frequencies > 0 Hz"),
    ({"kinds": ["receptance"], "outputs": ["machine.q"]}, 'unknown output "machine.q"'),
    ({"kinds": ["receptance"], "inputs": ["machine.Fq"]}, "machine.Fq"),
    ({"nmodes": 0}, "n must be 1 to 6"),
])
def test_bad_options_get_clear_messages(tmp_path, single_stage, options, message):
    path = tmp_path / "bad.uff"
    with pytest.raises(AnalysisError, match=message):
        write_uff(single_stage, path, **options)
    assert not path.exists()


def test_missing_pyuff_and_unwritable_file(tmp_path, single_stage, monkeypatch):
    with pytest.raises(ModelError, match="cannot write the file: No such file or directory"):
        write_uff(single_stage, tmp_path / "no" / "such.uff")
    monkeypatch.setitem(sys.modules, "pyuff", None)
    with pytest.raises(ModelError, match=r'writing UFF files needs pyuff: pip install '
                       r'"vibiso\[uff\]"'):
        write_uff(single_stage, tmp_path / "x.uff")


# ---------------------------------------------------------------------------- CLI

def test_cli_kinds_are_the_writers():
    from vibiso.cli.export import UFF_KINDS

    assert UFF_KINDS == KINDS


def test_cli_export_uff_round_trips(tmp_path):
    model = str(EXAMPLES / "paper_rafted.toml")
    path = tmp_path / "c.uff"
    status = cli.main(["export", model, "--format", "uff", "-o", str(path), "--frf",
                       "--kind", "accelerance", "--kind", "transmissibility",
                       "--input", "machine.Fz", "--input", "ground.z", "--output", "raft.z",
                       "--freq", "1:50:40", "--log"])
    assert status == 0
    system = vibiso.load(model)
    freq = np.geomspace(1, 50, 40)
    records = {(d["func_type"], *_labels(system, d)): d for d in _read(path) if d["type"] == 58}
    assert set(records) == {(4, "raft.z", "machine.Fz"), (5, "raft.z", "ground.z")}
    np.testing.assert_array_equal(
        records[4, "raft.z", "machine.Fz"]["data"],
        vibiso.frf(system, freq, ["machine.Fz"], ["raft.z"], kind="accelerance").values[:, 0, 0])
    assert cli.main(["export", model, "--format", "uff", "-o", str(path)]) == 0
    assert {d["type"] for d in _read(path)} == {164, 2411, 55}


@pytest.mark.parametrize(("args", "message"), [
    (["--format", "uff", "--input", "machine.Fz"], "--input: go with --frf"),
    (["--format", "uff", "--kind", "mobility", "--freq", "1:2:3"],
     "--kind, --freq: go with --frf"),
    (["--format", "uff", "--sol", "111"], "--sol goes with --format nastran"),
    (["--format", "nastran", "--output", "machine.z"], "--output: go with --format uff"),
    (["--format", "nastran", "--frf"], "--frf: go with --format uff"),
    (["--format", "uff", "--frf", "--kind", "transmissibility", "--input", "machine.Fz"],
     'kind "transmissibility" takes the unit foundation accelerations'),
])
def test_cli_bad_options(tmp_path, capsys, args, message):
    model = str(EXAMPLES / "paper_rafted.toml")
    assert cli.main(["export", model, "-o", str(tmp_path / "x"), *args]) == 1
    assert message in capsys.readouterr().err


# ---------------------------------------------------------------------------- docs/uff.md

def test_doc_example_writes_what_it_says(tmp_path, monkeypatch):
    import re
    from pathlib import Path

    doc = Path(__file__).resolve().parents[2] / "docs" / "uff.md"
    (block,) = re.findall(r"```python\n(.*?)```", doc.read_text(), flags=re.S)
    (tmp_path / "examples").symlink_to(EXAMPLES)
    monkeypatch.chdir(tmp_path)
    exec(compile(block, str(doc), "exec"), {})
    assert {d["type"] for d in _read(tmp_path / "rafted_modes.uff")} == {164, 2411, 55}
    records = [d for d in _read(tmp_path / "rafted.uff") if d["type"] == 58]
    assert sorted(d["id1"] for d in records) == sorted(
        f"{o} / {i}" for o in ("machine.z", "raft.z") for i in ("machine.Fz", "ground.z"))
    text = " ".join(doc.read_text().split())
    for kind in KINDS:
        assert f"| `{kind}` |" in text


def test_readme_uff_command_runs(tmp_path, monkeypatch):
    import shlex
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    (line,) = [line for line in (root / "README.md").read_text().splitlines()
               if line.startswith("vibiso export") and "--format uff" in line]
    args = shlex.split(line.split("#")[0])[1:]
    args[args.index("-o") + 1] = str(tmp_path / "readme.uff")
    monkeypatch.chdir(root)
    assert cli.main(args) == 0
    records = [d for d in _read(tmp_path / "readme.uff") if d["type"] == 58]
    assert {d["ordinate_spec_data_type"] for d in records} == {SPECIFIC["accelerance"]}


def test_options_are_checked_before_the_eigen_solution(tmp_path, single_stage, monkeypatch):
    import vibiso.io.uff as uff

    def solve_modes(*args, **kwargs):
        raise AssertionError("the modes were solved before the options were checked")

    monkeypatch.setattr(uff, "solve_modes", solve_modes)
    for options in ({"outputs": ["machine.q"]}, {"inputs": ["machine.Fq"]},
                    {"frequencies_hz": [1.0]}):
        with pytest.raises(AnalysisError):
            write_uff(single_stage, tmp_path / "x.uff", kinds=["receptance"], **options)
