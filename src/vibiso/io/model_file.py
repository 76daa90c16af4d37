"""Load a model from a TOML file or a dict, reporting every mistake in place.

The file format is described in ``docs/model-file.md``.  Errors name the file,
the element (``isolators[3] "I4"``) and the key, and nothing is built from a
model that failed to validate.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Mapping, Sequence
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypedDict

import numpy as np
from numpy.typing import NDArray
from pydantic import ValidationError

from ..errors import AnalysisError, ModelError, did_you_mean
from ..model import coerce
from ..model.builders import two_stage_isolator
from ..model.frequency_table import FrequencyTable
from ..model.labels import split_label
from ..model.system import LOAD_NAMES, Isolator, RigidBody, System, check_references, isolator_axes
from . import schema_errors
from .schema import (
    FOUNDATION_ENTRIES,
    BodyEntry,
    ForcingEntry,
    FrequencyTableEntry,
    IsolatorEntry,
    ModelFile,
    PointLoadEntry,
    PulseShockEntry,
)
from .shock_build import build_shock
from .toml_file import plain, read_toml

if TYPE_CHECKING:
    from ..model.cases import Forcing

# The analyses, the foundation and the CSV reader are imported where a model file uses
# them (load cases, forcing, a foundation, a table file), so that loading a model that
# has none imports no analysis.

__all__ = ["load_dict", "read_model_file"]


def read_model_file(source: str | PathLike[str] | Mapping[str, Any]
                    ) -> tuple[Mapping[str, Any], str | None]:
    """The content of a TOML model file (or a dict, as it is) and the file's name.

    :func:`vibiso.load` (:mod:`vibiso.io.parametrised`) builds the model from it.

    Parameters
    ----------
    source : path or mapping
        A path to a ``.toml`` model file, or the same content as a dict.

    Returns
    -------
    data : mapping
    file : str or None
        The path as given; None for a dict.

    Raises
    ------
    ModelError
        Naming the file, and the line of a TOML syntax error.
    """
    if isinstance(source, Mapping):
        return source, None
    if not isinstance(source, (str, PathLike)) or isinstance(source, bytes):
        raise ModelError("expected the path of a TOML model file (a str or a pathlib.Path), or "
                         f"the model as a dict, got {type(source).__name__}")
    if not str(source).strip():
        raise ModelError('expected the path of a TOML model file, got an empty path ("")')
    return read_toml(source, "model file"), str(Path(source))


def load_dict(data: Mapping[str, Any], file: str | None = None) -> System:
    """Build a :class:`~vibiso.model.system.System` from a model-file dict.

    Parameters
    ----------
    data : mapping
        The parsed model file.
    file : str, optional
        The file it came from, for error messages; files it names (frequency
        tables) are found relative to it, else to the working directory.
    """
    data = plain(data, file, lambda loc: _location(loc, data))
    try:
        parsed = ModelFile.model_validate(data)
    except ValidationError as err:
        raise _schema_error(err, data, file) from None
    base = Path(file).parent if file is not None else Path.cwd()
    try:
        with coerce.checked_once():  # a value the file gives several elements: checked once
            system = _build(parsed, base)
            system = build_shock(parsed, system, base)  # [[points]], [[shock]], clearances
    except ModelError as err:
        raise err.located(file=file) from None
    if parsed.foundation is not None:  # checked like every table, and held by the System
        from .foundation_build import build_foundation

        foundation = build_foundation(parsed.foundation, system, base, file)
        system = dataclasses.replace(system, foundation=foundation)
    return system


#: The lists whose entries errors name by index and name (``shock[0] "s"``).
_NAMED = ("bodies", "isolators", "points", "shock")


def _location(loc: list[Any], data: Any) -> tuple[str | None, str | None]:
    """``(element, key)`` for a path into the model: ``isolators[3] "I4"``, ``stiffness[2]``."""
    element = None
    if (len(loc) >= 2 and loc[0] in _NAMED and isinstance(loc[1], int)
            and isinstance(data, Mapping)):
        entries = data.get(loc[0])
        entry = entries[loc[1]] if isinstance(entries, (list, tuple)) and loc[1] < len(
            entries) else None
        name = entry.get("name") if isinstance(entry, Mapping) else None
        element = f"{loc[0]}[{loc[1]}]" + (f' "{name}"' if isinstance(name, str) else "")
        loc = loc[2:]
    key = "".join(f"[{part}]" if isinstance(part, int) else f".{part}" for part in loc)
    return element, key.lstrip(".") or None


def _build(model: ModelFile, base: Path) -> System:
    bodies = []
    for n, entry in enumerate(model.bodies):
        try:
            bodies.append(RigidBody(name=entry.name, mass=entry.mass, inertia=entry.inertia,
                                    cog=entry.cog))
        except ModelError as err:
            raise err.located(element=f'bodies[{n}] "{entry.name}"') from None
    # After the bodies, whose names RigidBody has checked (non-empty, not "ground").
    _check_names(model)
    intermediates, springs = [], []
    for n, iso_entry in enumerate(model.isolators):
        try:
            built = _isolator(iso_entry, base)
        except ModelError as err:
            raise err.located(element=f'isolators[{n}] "{iso_entry.name}"') from None
        if isinstance(built, Isolator):
            springs.append(built)
        else:
            mass, upper, lower = built
            intermediates.append(mass)
            springs += [upper, lower]
    gravity = coerce.as_vector(model.gravity, "gravity")
    load_cases = []
    for n, case_entry in enumerate(model.load_cases):
        from ..model.cases import LoadCase

        try:
            load_cases.append(LoadCase(name=case_entry.name, acceleration=case_entry.acceleration,
                                       loads=case_entry.loads, gravity=case_entry.gravity))
        except ModelError as err:
            raise err.located(element=f'load_cases[{n}] "{case_entry.name}"') from None
    forcing = []
    for n, forcing_entry in enumerate(model.forcing):
        try:
            forcing.append(_forcing(forcing_entry, bodies))
        except ModelError as err:
            raise err.located(element=f'forcing[{n}] "{forcing_entry.name}"') from None
    # DOF order: bodies in file order, then intermediate masses in isolator order.
    try:
        system = System(bodies=(*bodies, *intermediates), isolators=tuple(springs),
                        name=model.name, gravity=gravity, load_cases=tuple(load_cases),
                        forcing=tuple(forcing))
    except ModelError as err:
        raise _in_file_terms(err, model) from None
    _check_labels(system, model)
    return system


#: A two-stage isolator's lower spring takes these keys from lower_<key> when given.
_LOWER_KEYS = ("stiffness", "loss_factor", "damping", "frequency_table")


def _in_file_terms(err: ModelError, model: ModelFile) -> ModelError:
    """A System's error about ``body "B"`` or ``isolator "S"`` as the file's element and key.

    The System holds what the file's entries became: a two-stage isolator ``I1``
    is the body ``I1.mass`` and the springs ``I1.upper`` and ``I1.lower``.
    """
    match = re.fullmatch(r'(body|isolator) "(.*)"', err.element or "", flags=re.DOTALL)
    if match is None:
        return err
    kind, name = match.groups()
    bodies = {entry.name: n for n, entry in enumerate(model.bodies)}
    isolators = {entry.name: n for n, entry in enumerate(model.isolators)}
    key = err.key
    if kind == "body" and name in bodies:
        element = f'bodies[{bodies[name]}] "{name}"'
    elif kind == "isolator" and name in isolators:
        element = f'isolators[{isolators[name]}] "{name}"'
    else:
        owner, part = split_label(name)
        if owner not in isolators or (kind, part) not in (("body", "mass"),
                                                           ("isolator", "upper"),
                                                           ("isolator", "lower")):
            return err
        entry = model.isolators[isolators[owner]]
        element = f'isolators[{isolators[owner]}] "{owner}"'
        # A System's "I1.mass" comes from a two-stage I1: its intermediate is there.
        if part == "mass" and key == "cog" and entry.intermediate is not None \
                and entry.intermediate.cog is None:
            key = "point_a"
            message = f"{err.message} (the intermediate mass's cog, which defaults to point_a)"
            return ModelError(message, file=err.file, element=element, key=key)
        if part == "mass":
            key = f"intermediate.{key}" if key else "intermediate"
        elif part == "lower" and key in _LOWER_KEYS and getattr(entry, f"lower_{key}") is not None:
            key = f"lower_{key}"
    return ModelError(err.message, file=err.file, element=element, key=key)


def _forcing(entry: ForcingEntry, bodies: list[RigidBody]) -> Forcing:
    from ..model.cases import Forcing

    if (entry.frequency_hz is None) == (entry.rpm is None):
        raise ModelError("give exactly one of frequency_hz, or rpm (with an optional order)",
                         key="frequency_hz")
    if entry.order is not None and entry.rpm is None:
        raise ModelError("order goes with rpm: the frequency is rpm * order / 60", key="order")
    if entry.frequency_hz is not None:
        frequency = entry.frequency_hz
    else:
        rpm = coerce.as_scalar(entry.rpm, "rpm", minimum=0.0, strict=True)
        order = 1.0 if entry.order is None else coerce.as_scalar(entry.order, "order",
                                                                   minimum=0.0, strict=True)
        frequency = rpm * order / 60.0
    if entry.load is not None and entry.input is None:
        labels: str | Mapping[str, complex] = _point_input(entry.load, bodies)
    elif entry.input is not None and entry.load is None:
        labels = entry.input
    else:
        raise ModelError("give exactly one of input (load labels at a CoG) or load (a force "
                         "or moment at a point)", key="input")
    return Forcing(name=entry.name, frequency_hz=frequency, input=labels,
                   amplitude=entry.amplitude,
                   **({} if entry.band is None else {"band": entry.band}))


def _point_input(entry: PointLoadEntry, bodies: list[RigidBody]) -> dict[str, float]:
    """A unit point load as the load labels of its equivalent force and moment at the CoG."""
    known = {body.name: body for body in bodies}
    if entry.body not in known:
        raise ModelError(f'unknown body "{entry.body}"{did_you_mean(entry.body, known)}; '
                         f"bodies are: {', '.join(known)}", key="load.body")
    try:
        from ..analysis.excitation import PointLoad

        load = PointLoad(entry.body, entry.point, entry.direction, kind=entry.kind)
    except ModelError as err:
        raise ModelError(err.message, key=f"load.{err.key}") from None
    equivalent = load.at(known[entry.body].cog).real
    return {f"{entry.body}.{name}": float(value)
            for name, value in zip(LOAD_NAMES, equivalent) if value != 0}


def _check_labels(system: System, model: ModelFile) -> None:
    """Every load label in load cases and forcing names a body and a load."""
    places = [(f'load_cases[{n}] "{e.name}"', f"loads.{label}", label)
              for n, e in enumerate(model.load_cases) for label in e.loads]
    for n, e in enumerate(model.forcing):
        labels = [e.input] if isinstance(e.input, str) else list(e.input or ())
        places += [(f'forcing[{n}] "{e.name}"',
                    "input" if isinstance(e.input, str) else f"input.{label}", label)
                   for label in labels]
    for element, key, label in places:
        from ..analysis.response import load_vector

        try:
            load_vector(system, label)
        except AnalysisError as err:
            raise ModelError(str(err), element=element, key=key) from None


def _table(entry: FrequencyTableEntry | None, stiffness: Any, loss_factor: float, key: str,
           base: Path) -> FrequencyTable | None:
    """A frequency table from its entry: a CSV file, or the values inline."""
    if entry is None:
        return None
    try:
        static = coerce.as_six_by_six(stiffness, "stiffness", "stiffness")
        if entry.file is not None:
            extra = [k for k, v in entry.model_dump().items() if v is not None and k != "file"]
            if extra:
                raise ModelError(f"give a file or the values inline, not both ({', '.join(extra)})",
                                 key="file")
            from .frequency_table_csv import read_table_csv

            return read_table_csv(base / entry.file, static, loss_factor)
        if entry.frequency_hz is None:
            raise ModelError("give file, or frequency_hz with stiffness_ratio or stiffness "
                             "and/or loss_factor", key="frequency_hz")
        if entry.stiffness is not None and entry.stiffness_ratio is not None:
            raise ModelError("give stiffness_ratio or stiffness, not both", key="stiffness")
        n = len(entry.frequency_hz)
        ratio: Any = np.ones(n) if entry.stiffness_ratio is None else entry.stiffness_ratio
        if entry.stiffness is not None:
            absolute = coerce.as_float_array(entry.stiffness, "stiffness")
            diagonal = np.diag(static)
            if absolute.shape != (n, 6):
                raise ModelError(f"expected {n} rows of 6 values (along p, q, r, about p, q, "
                                 f"r), got shape {absolute.shape}", key="stiffness")
            if np.any(diagonal <= 0):
                raise ModelError("absolute stiffness needs a static stiffness > 0 on every "
                                 "axis to divide by; give stiffness_ratio", key="stiffness")
            ratio = absolute / diagonal
        loss = np.full(n, loss_factor) if entry.loss_factor is None else entry.loss_factor
        return FrequencyTable(frequencies_hz=entry.frequency_hz, ratio=ratio, loss_factor=loss)
    except ModelError as err:
        raise ModelError(err.message, key=f"{key}.{err.key}" if err.key else key) from None


class _Common(TypedDict):
    """The keys a single-stage isolator and a two-stage one's springs take alike."""

    body_b: str
    point_b: list[Any] | None
    axes: NDArray[np.float64]
    loss_factor: float
    damping: NDArray[np.float64] | list[Any]
    rated_load: float | None
    max_deflection: float | None
    formulation: str


def _isolator(entry: IsolatorEntry, base: Path) -> Isolator | tuple[RigidBody, Isolator,
                                                                  Isolator]:
    orient = entry.orientation
    axes = isolator_axes(rotations_deg=orient.rotations_deg,
                         axes=orient.axes.model_dump() if orient.axes else None,
                         matrix=orient.matrix) if orient else isolator_axes()
    table = _table(entry.frequency_table, entry.stiffness, entry.loss_factor,
                   "frequency_table", base)
    common = _Common(body_b=entry.body_b, point_b=entry.point_b, axes=axes,
                     loss_factor=entry.loss_factor,
                     damping=np.zeros(6) if entry.damping is None else entry.damping,
                     rated_load=entry.rated_load, max_deflection=entry.max_deflection,
                     formulation=entry.formulation)
    if entry.intermediate is None:
        for key in ("lower_stiffness", "lower_loss_factor", "lower_damping", "lower_rated_load",
                    "lower_max_deflection", "lower_frequency_table"):
            if getattr(entry, key) is not None:
                raise ModelError("only a two-stage isolator (one with an intermediate mass) "
                                 "has a lower spring", key=key)
        return Isolator(name=entry.name, body_a=entry.body_a, point_a=entry.point_a,
                        stiffness=entry.stiffness, table=table,
                        elastic_centre=entry.elastic_centre, **common)
    if entry.elastic_centre is not None:
        # Each spring's two points coincide, so either formulation acts there already.
        raise ModelError("a two-stage isolator's springs act at their own points (the upper "
                         "at point_a, the lower at point_b), which is their elastic centre; "
                         "elastic_centre is for a single-stage isolator", key="elastic_centre")
    mid = entry.intermediate
    lower_table = _table(
        entry.lower_frequency_table,
        entry.stiffness if entry.lower_stiffness is None else entry.lower_stiffness,
        entry.loss_factor if entry.lower_loss_factor is None else entry.lower_loss_factor,
        "lower_frequency_table", base)
    return two_stage_isolator(
        entry.name, entry.body_a, entry.point_a, entry.stiffness, mass=mid.mass,
        inertia=mid.inertia, cog=mid.cog, lower_stiffness=entry.lower_stiffness,
        lower_loss_factor=entry.lower_loss_factor, lower_damping=entry.lower_damping,
        lower_rated_load=entry.lower_rated_load, lower_max_deflection=entry.lower_max_deflection,
        table=table, lower_table=lower_table, **common)


def _check_names(model: ModelFile) -> None:
    """Duplicate and unknown names, with the indices the user wrote."""
    named: tuple[tuple[str, Sequence[BodyEntry | IsolatorEntry]], ...] = (
        ("bodies", model.bodies), ("isolators", model.isolators))
    for key, entries in named:
        seen: dict[str, int] = {}
        for n, entry in enumerate(entries):
            if entry.name in seen:
                raise ModelError(f'duplicate name "{entry.name}" (also {key}[{seen[entry.name]}])',
                                 element=f'{key}[{n}] "{entry.name}"', key="name")
            seen[entry.name] = n
    # A two-stage isolator adds the body <name>.mass and the springs <name>.upper and
    # <name>.lower; a clash with them is reported here, where the file's indices are known.
    taken = {"bodies": {e.name: n for n, e in enumerate(model.bodies)},
             "isolators": {e.name: n for n, e in enumerate(model.isolators)}}
    for n, entry in enumerate(model.isolators):
        if entry.intermediate is None:
            continue
        for key, made in (("bodies", f"{entry.name}.mass"), ("isolators", f"{entry.name}.upper"),
                          ("isolators", f"{entry.name}.lower")):
            if made in taken[key]:
                raise ModelError(
                    f'a two-stage isolator adds the name "{made}", which {key}[{taken[key][made]}] '
                    "already has; rename one of them",
                    element=f'isolators[{n}] "{entry.name}"', key="name")
    check_references([body.name for body in model.bodies], model.isolators)


def _schema_error(err: ValidationError, data: Mapping[str, Any], file: str | None) -> ModelError:
    """The first schema violation as a ModelError with element and key."""
    errors = err.errors()
    first = schema_errors.first_error(err)
    union = [e for e in errors if any(part in _UNION for part in e["loc"])]
    if first in union:
        # A forcing's input is a label or a table: pydantic reports both branches, tagged
        # "str" and "dict[str,float]".  A table's own mistake is the one to report.
        first = max(union, key=lambda e: len(e["loc"]))
        first = {**first, "loc": tuple(part for part in first["loc"] if part not in _UNION)}
        if len(first["loc"]) == len(union[0]["loc"]) - 1:
            element, key = _location(list(first["loc"]), data)
            return ModelError('expected a load label such as "machine.Fz", or a table of '
                              'labels and numbers such as { "machine.Fz" = 1.0 }, got '
                              f"{first['input']!r}", file=file, element=element, key=key)
    tagged = list(first["loc"])
    loc = schema_errors.plain_loc(tagged, ModelFile)
    kind = first["type"]
    if kind == "float_type" and any(part in _UNION for part in errors[0]["loc"]):
        message = f"expected a number (an amplitude), got {first['input']!r}"
    elif loc[:1] == ["foundation"] or (loc[:1] == ["shock"] and kind.startswith("union_tag")):
        message, loc = _branch_error(first, tagged, loc)
    elif loc[:1] == ["shock"] and kind == "extra_forbidden" and "record" in tagged \
            and loc[-1] in PulseShockEntry.model_fields:
        message = f"{loc[-1]} describe a pulse; a record's file holds its acceleration"
    elif loc[:1] == ["shock"] and kind == "missing" and "pulse" in tagged:
        message = f"a pulse needs {loc[-1]}"
    else:
        message = schema_errors.message(first, ModelFile)
    element, key = _location(loc, data)
    return ModelError(message, file=file, element=element, key=key)


def _branch_error(error: dict[str, Any], tagged: list[Any], loc: list[Any]
                  ) -> tuple[str, list[Any]]:
    """The message and location of a mistake in ``[foundation]``'s type or keys, or in
    whether a ``[[shock]]`` case is a pulse or a record."""
    kind = error["type"]
    if loc[0] == "shock":
        return "give a pulse (its shape) or a record (a CSV file), one of them", [*loc, "pulse"]
    if kind == "union_tag_not_found":
        return "missing required key", [*loc, "type"]
    if kind == "union_tag_invalid":
        tag = error["ctx"]["tag"]
        return (f'unknown type "{tag}"{did_you_mean(tag, FOUNDATION_ENTRIES)}; use one of '
                f"{', '.join(FOUNDATION_ENTRIES)}"), [*loc, "type"]
    type_ = tagged[1]
    fields = {name: f for name, f in FOUNDATION_ENTRIES[type_].model_fields.items()
              if name != "type"}
    required = [name for name, f in fields.items() if f.is_required()]
    if kind == "missing":
        return (f'missing required key for type = "{type_}"; it needs '
                f"{', '.join(required)}"), loc
    others = {name for entry in FOUNDATION_ENTRIES.values() for name in entry.model_fields}
    if kind == "extra_forbidden" and loc[-1] in others:
        return f'not a key of type = "{type_}"; it takes {", ".join(fields)}', loc
    return schema_errors.message(error, ModelFile), loc


#: The tags pydantic puts in an error's location for the branches of a union.
_UNION = ("str", "dict[str,float]")
