"""Issue 17 item 4: the study file and the catalogue are pydantic schemas in io/, with the
model file's located messages; [foundation] and [[shock]] are discriminated unions."""

from __future__ import annotations

import pytest

from vibiso import ModelError
from vibiso.io.catalogue import CATALOGUE_REQUIRED, read_catalogue
from vibiso.io.model_file import load_dict
from vibiso.study import read_study

BODIES = [{"name": "m", "mass": 100.0, "inertia": [1.0, 1.0, 1.0]}]


@pytest.mark.parametrize(("data", "match"), [
    ({"variables": {"b": {"lower": "a", "upper": 1.0}}},
     r"^s\.toml: variables\.b\.lower: input should be a valid number, got 'a'$"),
    ({"variables": {"b": {"lower": 0.0, "upper": 1.0, "stat": 0.5}}},
     r'^s\.toml: variables\.b\.stat: unknown key \(did you mean "start"\?\); allowed keys: '
     r"lower, upper, start$"),
    ({"objective": {"weights": {"decoupl": 1.0}}},
     r'objective\.weights\.decoupl: unknown key \(did you mean "decouple"\?\)'),
    ({"objective": {"transmitted": "forcin"}},
     r'objective\.transmitted: expected one of forcing, got \'forcin\' \(did you mean '),
    ({"constraints": {"max_deflection": -1.0}},
     r"^s\.toml: constraints\.max_deflection: input should be greater than 0, got -1\.0$"),
    ({"sweep": {"b": {"start": 0.0, "stop": 1.0, "num": 2, "count": 1}}},
     r"sweep\.b\.count: unknown key; allowed keys: start, stop, num$"),
    ({"tolerance": {"method": "sobl"}}, r'tolerance\.method: .*did you mean "sobol"'),
    ({"choices": [{"isolators": [], "catalogue": "x.csv"}]},
     r"choices\[0\]\.isolators: expected a list of names"),
])
def test_study_file_mistakes_are_located(data, match):
    with pytest.raises(ModelError, match=match):
        read_study(data, file="s.toml")


def test_a_catalogue_row_is_checked_at_its_line_and_column(tmp_path):
    path = tmp_path / "mounts.csv"
    path.write_text(",".join(CATALOGUE_REQUIRED) + "\nA,1000,1e5,1e5,1e5,0.1\n"
                    "B,1000,1e5,-1,1e5,0.1\n")
    with pytest.raises(ModelError, match=r"mounts\.csv: line 3, column stiffness_q: must be >= 0"):
        read_catalogue(path)
    study = tmp_path / "study.toml"
    study.write_text('[[choices]]\nisolators = ["I1"]\ncatalogue = "mounts.csv"\n')
    with pytest.raises(ModelError, match=r"study\.toml: choices\[0\]\.catalogue: .*mounts\.csv: "
                                         "line 3, column stiffness_q"):
        read_study(study)


@pytest.mark.parametrize(("extra", "match"), [
    ({"foundation": {"type": "csv", "file": "f.csv", "stiffness": [1.0]}},
     r'^m\.toml: foundation\.stiffness: not a key of type = "csv"; it takes file, kind, '
     r"positions, dofs$"),
    ({"foundation": {"stiffness": [1.0]}}, r"^m\.toml: foundation\.type: missing required key$"),
    ({"shock": [{"name": "s", "record": "r.csv", "rise_s": 0.001}]},
     r'^m\.toml: shock\[0\] "s"\.rise_s: rise_s describe a pulse'),
    ({"shock": [{"name": "s", "pulse": "half-sine", "record": "r.csv"}]},
     r'^m\.toml: shock\[0\] "s"\.pulse: give a pulse \(its shape\) or a record'),
])
def test_a_key_of_another_kind_is_refused_by_the_schema(extra, match):
    with pytest.raises(ModelError, match=match):
        load_dict({"bodies": BODIES, **extra}, file="m.toml")
