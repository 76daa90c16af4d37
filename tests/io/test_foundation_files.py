"""The one CSV reader (foundation FRFs and frequency tables) on bad and odd files,
and the model file's [foundation] checked by vibiso.load (issue 9)."""

import re
import tomllib
from pathlib import Path

import numpy as np
import pytest

import vibiso
from vibiso.errors import ModelError
from vibiso.io.foundation_csv import read_foundation_csv
from vibiso.io.frequency_table_csv import read_table_csv

ROOT = Path(__file__).resolve().parents[2]
GOOD = ("frequency_hz,row,col,re,im\n"
        "10.0,I1.x,I1.x,1e-8,-1e-9\n10.0,I1.y,I1.y,2e-8,0\n10.0,I1.z,I1.z,3e-8,-2e-9\n"
        "20.0,I1.x,I1.x,2e-8,-1e-9\n20.0,I1.y,I1.y,4e-8,0\n20.0,I1.z,I1.z,6e-8,-2e-9\n")
TABLE = "frequency_hz,ratio,loss_factor\n5,1.0,0.05\n20,1.4,0.08\n80,2.0,0.12\n"
STATIC = np.diag([1e6, 1e6, 1e6, 1e4, 1e4, 1e4])


def _foundation(path):
    return read_foundation_csv(path)


def _table(path):
    return read_table_csv(path, STATIC, 0.02)


READERS = {"foundation": (_foundation, GOOD), "frequency table": (_table, TABLE)}


@pytest.mark.parametrize("reader", READERS)
def test_a_byte_order_mark_is_accepted(tmp_path, reader):
    read, text = READERS[reader]
    plain, marked = tmp_path / "plain.csv", tmp_path / "marked.csv"
    plain.write_text(text, encoding="utf-8")
    marked.write_text(text, encoding="utf-8-sig")
    assert marked.read_bytes()[:3] == b"\xef\xbb\xbf"
    a, b = read(plain), read(marked)
    for name in ("receptance", "ratio", "loss_factor"):
        if hasattr(a, name):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


@pytest.mark.parametrize("reader", READERS)
@pytest.mark.parametrize("encode, found", [
    (lambda t: ("# für\n" + t).encode("latin-1"), r"line 1: byte 0xfc is not UTF-8"),
    (lambda t: t.encode("utf-16"), r"is UTF-16 text"),
    (lambda t: b"\x00\x01\x02\xff\xfe" * 20, r"not UTF-8|UTF-16|binary"),
    (lambda t: t.encode() + b"\x00\x00", r"a NUL character: this is a binary file"),
])
def test_a_file_that_is_not_utf8_text_names_the_file(tmp_path, reader, encode, found):
    read, text = READERS[reader]
    path = tmp_path / "bad.csv"
    path.write_bytes(encode(text))
    with pytest.raises(ModelError, match=re.escape(str(path)) + ".*(" + found + ").*must be "
                                                                  "UTF-8 text"):
        read(path)


@pytest.mark.parametrize("reader, edit, found", [
    ("foundation", lambda t: t.replace("re,im", "re,re"),
     r'the column "re" is given twice; each column once'),
    ("frequency table", lambda t: t.replace("ratio,loss_factor", "ratio,ratio"),
     r'the column "ratio" is given twice'),
    ("foundation", lambda t: t.replace("20.0,I1.y,I1.y,4e-8,0", "20.0,I1.y,I1.y,4e-8"),
     r"line 6: 4 values, but the header has 5 columns \(frequency_hz, row, col, re, im\)"),
    ("foundation", lambda t: t.replace("20.0,I1.y,I1.y,4e-8,0", "20.0,I1.y,I1.y,4e-8,0,7"),
     r"line 6: 6 values, but the header has 5 columns"),
    ("frequency table", lambda t: t.replace("20,1.4,0.08", "20,1.4"),
     r"line 3: 2 values, but the header has 3 columns"),
    ("frequency table", lambda t: t.replace("20,1.4,0.08", "20,1.4,0.08,9"),
     r"line 3: 4 values, but the header has 3 columns"),
    ("frequency table", lambda t: t.replace("20,1.4", "20,abc"),
     r'line 3, column ratio: "abc" is not a number'),
    ("foundation", lambda t: t.replace("20.0,I1.x,I1.x,2e-8", "20.0,I1.x,I1.x,nan"),
     r'line 5, column re: "nan" is not a finite number'),
    ("foundation", lambda t: t.replace("10.0,I1.y,I1.y", "10.0,I1.y,I1.q"),
     r'line 3, column col: "I1.q" is not <point>.<dof>'),
    ("frequency table", lambda t: t.replace("frequency_hz,", "freq,"),
     r'unknown column "freq"; columns are frequency_hz, ratio'),
    ("frequency table", lambda t: "ratio,loss_factor\n1.0,0.05\n",
     r"no frequency_hz column"),
])
def test_bad_rows_and_columns_name_the_file_the_line_and_the_column(tmp_path, reader, edit,
                                                                     found):
    read, text = READERS[reader]
    path = tmp_path / "bad.csv"
    path.write_text(edit(text))
    with pytest.raises(ModelError, match=re.escape(str(path)) + ".*" + found):
        read(path)


def test_a_bad_table_csv_in_a_model_names_the_model_the_isolator_and_the_csv(tmp_path):
    (tmp_path / "t.csv").write_text(TABLE.replace("ratio,loss_factor", "ratio,ratio"))
    model = tmp_path / "m.toml"
    model.write_text(
        '[[bodies]]\nname = "m"\nmass = 1.0\ninertia = [1.0, 1.0, 1.0]\n'
        '[[isolators]]\nname = "k"\nbody_a = "m"\npoint_a = [0.0, 0.0, 0.0]\n'
        'stiffness = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\nfrequency_table = { file = "t.csv" }\n')
    pattern = (re.escape(str(model)) + r': isolators\[0\] "k"\.frequency_table\.file: '
               + re.escape(str(tmp_path / "t.csv")) + r': the column "ratio" is given twice')
    with pytest.raises(ModelError, match=pattern):
        vibiso.load(model)


# --- [foundation] is checked by vibiso.load -------------------------------------

def _model(tmp_path, table):
    lines = [f"{key} = {_toml(value)}" for key, value in table.items()]
    text = (ROOT / "examples" / "paper_single_stage.toml").read_text()
    path = tmp_path / "model.toml"
    path.write_text(text + "\n[foundation]\n" + "\n".join(lines) + "\n")
    return path


def _toml(value):
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, dict):
        return "{ " + ", ".join(f'"{k}" = {_toml(v)}' for k, v in value.items()) + " }"
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return repr(value)


PLATE = {"type": "infinite_plate", "thickness": 0.02, "youngs_modulus": 210e9,
         "density": 7850.0}


@pytest.mark.parametrize("table, found", [
    ({"type": "raft", "stiffness": [1e8] * 3},
     r'foundation\.type: unknown type "raft"; use one of springs, infinite_plate, csv, uff'),
    ({"type": "springs"}, r'foundation\.stiffness: missing required key for type = "springs"'),
    ({"type": "infinite_plate", "thickness": 0.02},
     r'foundation\.youngs_modulus: missing required key for type = "infinite_plate"; it needs '
     r"thickness, youngs_modulus, density"),
    ({"type": "csv"}, r'foundation\.file: missing required key for type = "csv"'),
    ({"type": "springs", "stiffness": [1e8, -1e8, 1e8]},
     r"foundation\.stiffness: spring stiffnesses must be > 0"),
    ({"type": "springs", "stiffness": [1e8] * 3, "loss_factor": -0.1},
     r"foundation\.loss_factor: .*0"),
    ({**PLATE, "thickness": -0.02}, r"foundation\.thickness: .*> 0"),
    ({**PLATE, "density": 0.0}, r"foundation\.density: .*> 0"),
    ({**PLATE, "poisson_ratio": 0.7},
     r"foundation\.poisson_ratio: must be between -1 and 0\.5 \(exclusive\), got 0\.7"),
    ({**PLATE, "normal": [0.0, 0.0, 0.0]}, r"foundation\.normal: must not be the zero vector"),
    ({"type": "springs", "stiffness": [1e8] * 3, "points": ["I1", "I1"]},
     r"foundation\.points: point labels must be unique"),
    ({"type": "csv", "file": "no-such.csv"},
     r"foundation\.file: .*no-such\.csv: cannot read the CSV file"),
    ({"type": "csv", "file": "deck.csv", "kind": "mobilty"},
     r'foundation\.kind: unknown kind "mobilty" \(did you mean "mobility"\?\)'),
    ({"type": "csv", "file": "deck.csv", "dofs": 4},
     r"foundation\.dofs: expected 3 or 6 DOFs per point, got 4"),
    ({"type": "uff", "file": "no-such.uff", "nodes": {"101": "I1"}},
     r"foundation\.file: .*no-such\.uff: cannot read the file"),
    ({"type": "csv", "file": "dup.csv"}, r'foundation\.file: .*dup\.csv: the column "re" is '
                                          r"given twice"),
    ({"type": "csv", "file": "deck.csv", "positions": {"P1": [0.0, 0.0, 0.0]}},
     r"foundation\.positions: no position for the points I1"),
])
def test_every_foundation_mistake_fails_vibiso_load(tmp_path, table, found):
    (tmp_path / "deck.csv").write_text(GOOD)
    (tmp_path / "dup.csv").write_text(GOOD.replace("re,im", "re,re"))
    path = _model(tmp_path, table)
    with pytest.raises(ModelError, match=re.escape(str(path)) + ": " + found):
        vibiso.load(path)
    # the dict API says the same, without the file
    data = tomllib.loads(path.read_text())
    if "file" not in table:
        with pytest.raises(ModelError, match="^" + found):
            vibiso.load(data)


def test_a_good_foundation_loads_and_is_the_same_as_load_foundation(tmp_path):
    from vibiso.io import load_foundation
    (tmp_path / "deck.csv").write_text(GOOD)
    for table in (PLATE, {"type": "csv", "file": "deck.csv",
                          "positions": {"I1": [1.0, 0.5, -0.95]}}):
        path = _model(tmp_path, table)
        system = vibiso.load(path)
        assert system.ndof == 6
        assert isinstance(load_foundation(path, system), vibiso.Foundation)


def test_uff_without_pyuff_is_a_model_error_naming_the_extra(tmp_path, monkeypatch):
    import sys
    monkeypatch.setitem(sys.modules, "pyuff", None)  # import pyuff now fails
    from vibiso.io.foundation_uff import read_foundation_uff
    (tmp_path / "deck.uff").write_text("    -1\n")
    with pytest.raises(ModelError, match=r"deck\.uff: reading UFF files needs pyuff: pip "
                       r'install "vibiso\[uff\]" \(in a clone of the repository: '
                       r'pip install "\.\[uff\]"\)'):
        read_foundation_uff(tmp_path / "deck.uff", {101: "I1"})
    # vibiso.load checks the table and that the file is there; load_foundation needs pyuff
    path = _model(tmp_path, {"type": "uff", "file": "deck.uff", "nodes": {"101": "I1"}})
    assert vibiso.load(path).ndof == 6
    from vibiso.io import load_foundation
    with pytest.raises(ModelError, match=r"foundation\.file: reading UFF files needs pyuff"):
        load_foundation(path)
