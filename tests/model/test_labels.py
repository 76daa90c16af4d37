"""The one label parser and index (vibiso.model.labels)."""

import pytest

from vibiso.errors import AnalysisError
from vibiso.model.labels import LOAD_NAMES, label_index, load_index, pick, split_label


def test_split_label_splits_at_the_last_dot():
    assert split_label("genset.Fz") == ("genset", "Fz")
    assert split_label("deck.aft.rz") == ("deck.aft", "rz")
    assert split_label("Fz") == ("", "Fz")


def test_label_index_finds_or_names_the_nearest():
    labels = ("genset.x", "genset.y", "raft.z")
    assert label_index(labels, "raft.z", "output") == 2
    with pytest.raises(AnalysisError, match=r'unknown output "raft\.zz" \(did you mean '
                                             r'"raft\.z"\?\); known: genset\.x, genset\.y, '
                                             r"raft\.z"):
        label_index(labels, "raft.zz", "output")
    with pytest.raises(AnalysisError, match=r'unknown DOF "q"; a DOF is <body>'):
        label_index(labels, "q", "DOF", allowed="a DOF is <body>.x|y|z|rx|ry|rz")


def test_pick_takes_the_only_label_when_none_is_named():
    assert pick(("a.Fz",), None, "input") == 0
    assert pick(("a.Fz", "b.Fz"), "b.Fz", "input") == 1
    with pytest.raises(AnalysisError, match=r"name the input: one of a\.Fz, b\.Fz"):
        pick(("a.Fz", "b.Fz"), None, "input")


def test_load_index_is_the_row_of_the_generalised_load():
    assert load_index(["genset", "raft"], "raft.My") == 6 + LOAD_NAMES.index("My")
    with pytest.raises(AnalysisError, match=r'unknown input "raft\.Fw".*an input is '
                                             r"<body>\.Fx\|Fy\|Fz\|Mx\|My\|Mz with a body of "
                                             "genset, raft"):
        load_index(["genset", "raft"], "raft.Fw")
