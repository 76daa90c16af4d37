"""Issue 17 item 4: one TOML reader, so a model file and a study file with the same fault
get the same message, naming the file."""

from __future__ import annotations

import pytest

import vibiso
from vibiso import ModelError
from vibiso.study import read_study

FAULTS = [
    (b"a = [1,\n", r"TOML syntax error: .*\(at end of document, after line 1\)"),
    (b"\xff\xfe[a]\n", r"the file is UTF-16 text; a {what} must be UTF-8"),
    ('name = "\xe9"\n'.encode("latin-1"),
     r"not UTF-8 text: byte 0xe9 at line 1, column 9 .*save the {what} as UTF-8"),
    (b"a = " + b"[" * 100_000 + b"]" * 100_000 + b"\n",
     r"TOML: arrays or tables nested too deeply to read \(line 1\); a {what}'s deepest"),
    (b"a = " + b"1" * 5000 + b"\n",
     r'TOML: line 1 \(key "a"\): an integer of more than \d+ digits; a number must be finite'),
]


@pytest.mark.parametrize(("content", "match"), FAULTS)
def test_a_model_and_a_study_file_with_one_fault_get_one_message(tmp_path, content, match):
    path = tmp_path / "f.toml"
    path.write_bytes(content)
    for read, what in ((vibiso.load, "model file"), (read_study, "study file")):
        with pytest.raises(ModelError, match=r"^.*f\.toml: " + match.format(what=what)):
            read(path)


def test_an_unreadable_study_file_is_named(tmp_path):
    with pytest.raises(ModelError, match=r"no\.toml: cannot read the study file: No such file"):
        read_study(tmp_path / "no.toml")
    with pytest.raises(ModelError, match=r"^expected the path of a TOML study file"):
        read_study(5)


def test_an_integer_too_large_for_a_float_in_a_study_names_its_key():
    with pytest.raises(ModelError, match=r"^s\.toml: sweep\.beta\[0\]: an integer of 401 digits "
                                         "is too large"):
        read_study({"sweep": {"beta": [10 ** 400]}}, file="s.toml")
