"""Mutated examples: every outcome is finite results or a VibisoError naming the culprit.

Hypothesis mutates the four shipped models (examples/*.toml): deleted keys,
values of the wrong type, extreme and non-finite numbers, corrupted bytes and
other encodings.  Each mutant either loads, and its modes (its static
equilibrium where it has one, and its forcing check) are finite, with only
vibiso's own warnings; or loading raises a VibisoError whose message names the
file and the key, element or line at fault.  Never a traceback, never a nan.
"""

import copy
import math
import tomllib
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import vibiso
from tests.conftest import EXAMPLES
from vibiso import AnalysisError, ModelError, VibisoError, VibisoWarning
from vibiso.errors import RigidBodyModeWarning
from vibiso.io.model_file import load_dict

pytestmark = pytest.mark.slow

FILES = sorted(EXAMPLES.glob("*.toml"))
TEXTS = {path: path.read_bytes() for path in FILES}
DATA = {path: tomllib.loads(text.decode("utf-8")) for path, text in TEXTS.items()}
# The examples have no frequency table or point load, so one seed adds them (dict mutants only).
_TABLED = copy.deepcopy(DATA[EXAMPLES / "genset_on_raft.toml"])
_TABLED["isolators"][0]["frequency_table"] = {
    "frequency_hz": [10.0, 100.0, 1000.0], "stiffness_ratio": [1.0, 1.35, 1.9],
    "loss_factor": [0.08, 0.11, 0.15]}
_TABLED["isolators"][1]["frequency_table"] = {
    "frequency_hz": [5.0, 50.0], "stiffness": [[1.3e6, 4.4e5, 4.4e5, 500.0, 500.0, 500.0]] * 2}
_TABLED["forcing"][0]["load"] = {"body": "genset", "point": [0.8, 0.0, 0.4],
                                 "direction": [0, 0, 1]}
del _TABLED["forcing"][0]["input"]
SEEDS = [(path, DATA[path]) for path in FILES] + [(EXAMPLES / "genset_on_raft.toml", _TABLED)]
MUTATIONS = settings(max_examples=400, deadline=None, derandomize=True, database=None,
                     suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

#: Numbers a careless or hostile user might write.
EXTREMES = [1e308, -1e308, math.nan, math.inf, -math.inf, 0.0, 0, -1.0, -1e-3, 1e-300, 1e150]
#: Values of the wrong type for whatever they replace.
WRONG_TYPES = ["1.0", "", True, [], [1.0], {"a": 1.0}, [[1.0, 2.0], [3.0]], [None]]

#: Failures in code this test does not own (engine/, analysis/), skipped by name until
#: they are fixed there; each entry is (name, predicate on the mutant's outcome).
KNOWN_ELSEWHERE: list[tuple[str, object]] = []
#: The AnalysisError of a solve whose (dynamic or static) stiffness is numerically singular (a model
#: whose stiffnesses span 1e20 or more, e.g. a lever arm of 1e12 m): it names the frequency.
SINGULAR = "numerically singular"


def _paths(value, prefix=()):
    """Every path into a parsed model: keys of tables and indices of arrays."""
    out = []
    if isinstance(value, dict):
        for key, item in value.items():
            out.append((*prefix, key))
            out += _paths(item, (*prefix, key))
    elif isinstance(value, list):
        for n, item in enumerate(value):
            out.append((*prefix, n))
            out += _paths(item, (*prefix, n))
    return out


def _numeric_paths(data):
    return [p for p in _paths(data) if isinstance(_get(data, p), (int, float))
            and not isinstance(_get(data, p), bool)]


def _get(data, path):
    for part in path:
        data = data[part]
    return data


def _set(data, path, value):
    _get(data, path[:-1])[path[-1]] = value


def _delete(data, path):
    del _get(data, path[:-1])[path[-1]]


@st.composite
def mutants(draw):
    """("dict", path, data) or ("bytes", path, content): one mutated example."""
    seed = draw(st.sampled_from(range(len(SEEDS))))
    path = SEEDS[seed][0]
    kinds = ["delete", "type", "extreme", "extreme", "scale"]
    if seed < len(FILES):
        kinds += ["bytes", "encoding"]
    kind = draw(st.sampled_from(kinds))
    data = copy.deepcopy(SEEDS[seed][1])
    if kind == "delete":
        for _ in range(draw(st.integers(1, 2))):
            where = draw(st.sampled_from(_paths(data)))
            _delete(data, where)
            if not _paths(data):
                break
        return "dict", path, data
    if kind == "type":
        where = draw(st.sampled_from(_paths(data)))
        old = _get(data, where)
        new = draw(st.sampled_from([*WRONG_TYPES, [old], {"value": old}]))
        _set(data, where, new)
        return "dict", path, data
    if kind == "extreme":
        for _ in range(draw(st.integers(1, 3))):
            where = draw(st.sampled_from(_numeric_paths(data)))
            _set(data, where, draw(st.sampled_from(EXTREMES)))
        return "dict", path, data
    if kind == "scale":  # finite numbers whose products may overflow or underflow
        for _ in range(draw(st.integers(1, 4))):
            where = draw(st.sampled_from(_numeric_paths(data)))
            _set(data, where, _get(data, where) * 10.0 ** draw(st.integers(-300, 300)))
        return "dict", path, data
    content = bytearray(TEXTS[path])
    if kind == "bytes":
        for _ in range(draw(st.integers(1, 6))):
            at = draw(st.integers(0, len(content) - 1))
            action = draw(st.sampled_from(["flip", "insert", "delete", "truncate"]))
            if action == "flip":
                content[at] ^= draw(st.integers(1, 255))
            elif action == "insert":
                content[at:at] = draw(st.binary(min_size=1, max_size=4))
            elif action == "delete":
                del content[at:at + draw(st.integers(1, 40))]
            else:
                del content[at:]
            if not content:
                content = bytearray(b"\x00")
        return "bytes", path, bytes(content)
    text = TEXTS[path].decode("utf-8")
    comment = "# f\u00fcr Gr\u00f6\u00dfe \u00b0C\n"
    encoding = draw(st.sampled_from(["latin-1", "cp1252", "utf-16", "utf-16-le", "utf-32",
                                     "utf-8-sig", "utf-8"]))
    return "bytes", path, (comment + text).encode(encoding)


def _names_the_culprit(err: VibisoError, file: str) -> bool:
    if not isinstance(err, ModelError) or err.file is None or not err.file.endswith(file):
        return False
    message = str(err)
    return bool(err.element or err.key or "line " in message or "UTF" in message)


def _finite(*arrays) -> bool:
    return all(np.all(np.isfinite(np.asarray(a, dtype=complex))) for a in arrays)


def _known(outcome) -> str | None:
    for name, matches in KNOWN_ELSEWHERE:
        if matches(outcome):
            return name
    return None


def _check(kind, path, content, tmp_path):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            if kind == "dict":
                system = load_dict(content, file=str(path))
            else:
                target = tmp_path / path.name
                target.write_bytes(content)
                system = vibiso.load(target)
        except VibisoError as err:
            assert _names_the_culprit(err, path.name), f"no culprit named: {err}"
            assert not [w for w in caught if not issubclass(w.category, VibisoWarning)]
            return "refused"
        modes = vibiso.solve_modes(system)
        assert _finite(modes.frequencies_hz, modes.shapes), "modes are not finite"
        rigid = any(issubclass(w.category, RigidBodyModeWarning) for w in caught)
        try:
            static = vibiso.solve_static(system)
        except AnalysisError as err:  # rigid-body modes, or stiffnesses beyond double precision
            assert rigid or SINGULAR in str(err), \
                f"static refused a model without rigid-body modes: {err}"
        else:
            for case in static:
                assert _finite(case.displacements, case.ground_reaction), "static not finite"
        try:
            checks = vibiso.check_forcing(system)
        except AnalysisError as err:  # forces on the foundation need an isolator to it
            assert SINGULAR in str(err) or not any(iso.grounded for iso in system.isolators), \
                str(err)
            checks = []
        for check in checks:
            assert _finite(check.transmitted, check.summed_vertical_force,
                           [f for _, f, _ in check.nearest]), "forcing check not finite"
        first = system.bodies[0].name
        try:
            response = vibiso.frf(system, [0.5, 7.0, 110.0], [f"{first}.Fz"], [f"{first}.z"])
        except AnalysisError as err:  # a response at 0 Hz or of a free model is refused
            assert rigid or SINGULAR in str(err), str(err)
        else:
            assert _finite(response.values), "frf not finite"
        leaked = [f"{w.category.__name__}: {w.message}" for w in caught
                  if not issubclass(w.category, VibisoWarning)]
        assert not leaked, leaked
    return "loaded"


@MUTATIONS
@given(mutant=mutants())
def test_mutated_examples_load_or_name_the_culprit(mutant, tmp_path_factory):
    kind, path, content = mutant
    tmp_path = tmp_path_factory.mktemp("mutant", numbered=True)
    try:
        event(_check(kind, path, content, tmp_path))
    except Exception as err:
        known = _known((kind, path, content, err))
        if known is None:
            raise
        event(f"skipped, known elsewhere: {known}")
