"""The study file's schema: which keys exist, which are required, their types and ranges.

Like the model file's (:mod:`vibiso.io.schema`), it checks the file's shape:
unknown and missing keys, numbers versus strings, finite numbers, whole numbers,
the allowed values of a choice.  What the values mean together (bounds in order,
a start inside them, a power-of-2 Sobol sample) is checked when the
:class:`~vibiso.study.spec.Study` is built from it (:func:`vibiso.study.read_study`).
``docs/studies.md`` documents every key.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    PlainValidator,
    Tag,
    ValidationError,
)

from ..errors import ModelError
from . import schema_errors
from .toml_file import plain

__all__ = ["StudyFile", "VariableEntry", "ChoiceEntry", "ObjectiveEntry", "FrequenciesEntry",
           "TransmittedEntry", "WeightsEntry", "ConstraintsEntry", "OptimiseEntry",
           "ParetoEntry", "RangeEntry", "ToleranceEntry", "parse_study", "OBJECTIVE_TERMS",
           "OPTIMISE_METHODS", "SAMPLING_METHODS", "DISTRIBUTIONS"]

#: The objective's terms, each minimised (a weighted sum when there are several).
OBJECTIVE_TERMS = ("decouple", "frequencies", "transmitted", "deflection")
#: ``[optimise] method``: scipy.optimize's local methods and its global search.
OPTIMISE_METHODS = ("SLSQP", "trust-constr", "differential_evolution")
#: ``[tolerance] method``: scrambled Sobol or Halton points (scipy.stats.qmc) or plain
#: pseudo-random Monte Carlo.
SAMPLING_METHODS = ("sobol", "halton", "random")
#: ``[tolerance] distribution``.
DISTRIBUTIONS = ("normal", "uniform")


def _names(value: Any) -> tuple[str, ...]:
    """One name or a non-empty list of them."""
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not value or not all(
            isinstance(v, str) and v for v in value):
        raise ValueError(f'expected a list of names such as ["machine.y"], got {value!r}')
    return tuple(value)


def _frame(value: Any) -> str | list[Any]:
    if not isinstance(value, (str, list)):
        raise ValueError('expected "global", "principal", "tra" or a frame\'s axes (three '
                         f"rows), got {value!r}")
    return value


def _direction(value: Any) -> str | list[Any]:
    if not isinstance(value, (str, list)):
        raise ValueError(f'expected "x", "y", "z" or a direction, got {value!r}')
    return value


#: DOF labels, isolator names, part numbers, objective terms: a name or a list of them.
Names = Annotated[tuple[str, ...], PlainValidator(_names)]
Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]


class _Entry(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False)


class VariableEntry(_Entry):
    lower: float
    upper: float
    start: float | None = None


class ChoiceEntry(_Entry):
    name: str | None = None
    isolators: Names
    catalogue: str
    parts: Names | None = None


class FrequenciesEntry(_Entry):
    below: Positive | None = None
    above: Positive | None = None
    clear: bool | None = None


class TransmittedEntry(_Entry):
    band: Annotated[list[Positive], Field(min_length=2, max_length=2)]
    points: Annotated[int, Field(ge=2)] = 50


class WeightsEntry(_Entry):
    decouple: NonNegative | None = None
    frequencies: NonNegative | None = None
    transmitted: NonNegative | None = None
    deflection: NonNegative | None = None


def _table_or_word(value: Any) -> str:
    return "~table" if isinstance(value, Mapping) else "~word"


class ObjectiveEntry(_Entry):
    decouple: Names = ()
    frequencies: FrequenciesEntry | None = None
    transmitted: Annotated[Annotated[Literal["forcing"], Tag("~word")]
                           | Annotated[TransmittedEntry, Tag("~table")],
                           Discriminator(_table_or_word)] | None = None
    deflection: bool = False
    weights: WeightsEntry = Field(default_factory=WeightsEntry)
    frame: Annotated[str | list[Any], PlainValidator(_frame)] = "global"
    torque_axis: Annotated[str | list[Any], PlainValidator(_direction)] | None = None


class ConstraintsEntry(_Entry):
    rated_load: bool = False
    max_deflection: bool | Positive | None = None
    min_hz: Positive | None = None
    max_hz: Positive | None = None
    clear_of_forcing: Positive | None = None
    min_purity: Positive | None = None


class OptimiseEntry(_Entry):
    method: Literal["SLSQP", "trust-constr", "differential_evolution"] | None = None
    starts: Annotated[int, Field(ge=1)] = 1
    seed: Annotated[int, Field(ge=0)] = 0
    maxiter: Annotated[int, Field(ge=1)] = 200
    tolerance: Positive = 1e-12
    gradients: Literal["auto", "differences"] = "auto"


class ParetoEntry(_Entry):
    objectives: Names
    points: Annotated[int, Field(ge=2)] = 5


class RangeEntry(_Entry):
    start: float
    stop: float
    num: int = Field(ge=1)


def _list_or_table(value: Any) -> str:
    return "~range" if isinstance(value, Mapping) else "~values"


#: A swept parameter: its values, or a range ``{ start, stop, num }``.
SweepEntry = Annotated[Annotated[Annotated[list[float], Field(min_length=1)], Tag("~values")]
                       | Annotated[RangeEntry, Tag("~range")], Discriminator(_list_or_table)]


class CovEntry(_Entry):
    cov: NonNegative


class StdEntry(_Entry):
    std: NonNegative


class ToleranceEntry(_Entry):
    samples: Annotated[int, Field(ge=2)] = 256
    seed: Annotated[int, Field(ge=0)] = 0
    method: Literal["sobol", "halton", "random"] = "sobol"
    distribution: Literal["normal", "uniform"] = "normal"
    stiffness: CovEntry | None = None
    mass: CovEntry | None = None
    cog: StdEntry | None = None
    position: StdEntry | None = None
    percentiles: Annotated[list[NonNegative],
                           Field(min_length=1)] = Field(default_factory=lambda: [5.0, 50.0, 95.0])


class StudyFile(_Entry):
    variables: dict[str, VariableEntry] = Field(default_factory=dict)
    choices: list[ChoiceEntry] = Field(default_factory=list)
    objective: ObjectiveEntry = Field(default_factory=ObjectiveEntry)
    constraints: ConstraintsEntry = Field(default_factory=ConstraintsEntry)
    optimise: OptimiseEntry = Field(default_factory=OptimiseEntry)
    pareto: ParetoEntry | None = None
    sweep: dict[str, SweepEntry] = Field(default_factory=dict)
    tolerance: ToleranceEntry | None = None


#: The tags of the study schema's unions, which are no keys of the file.
_TAGS = ("~word", "~table", "~values", "~range")


def parse_study(data: Mapping[str, Any], file: str | None = None) -> StudyFile:
    """The study file's content checked against the schema.

    Parameters
    ----------
    data : mapping
        The parsed TOML (:func:`vibiso.io.toml_file.read_toml`), or the same as a dict.
    file : str, optional
        The study file, for messages.

    Raises
    ------
    ModelError
        ``file: key: what was wrong; what is allowed`` for the first mistake.
    """
    data = plain(data, file, what="study")
    try:
        return StudyFile.model_validate(data)
    except ValidationError as err:
        raise _error(err, file) from None


#: What a value of each type is, for the message of a union of plain types.
_KINDS = {"bool": "true or false", "float": "a number", "int": "a whole number",
          "str": "a name", "list": "a list"}


def _error(err: ValidationError, file: str | None) -> ModelError:
    """The first schema violation as a ModelError naming the key."""
    first = schema_errors.first_error(err)
    loc = [part for part in schema_errors.plain_loc(first["loc"], StudyFile)
           if part not in _TAGS]
    message = schema_errors.message(first, StudyFile)
    # A union of plain types (frame = "global" or a list) reports each branch, its
    # type last in the location: one message for them all, at the key.
    siblings = [e for e in err.errors() if e["loc"][:-1] == first["loc"][:-1]]
    kinds = [_KINDS.get(str(e["loc"][-1]).split("[")[0].removeprefix("constrained-"))
             for e in siblings]
    if len(siblings) > 1 and all(kinds):
        loc = loc[:-1]
        fitting = [e for e in siblings if not e["type"].endswith("_type")]
        message = (schema_errors.message(fitting[0], StudyFile) if fitting else
                   f"expected {' or '.join(dict.fromkeys(map(str, kinds)))}, got "
                   f"{first['input']!r}")
    elif first["type"] == "value_error" and loc and isinstance(loc[-1], int):
        loc = loc[:-1]  # a name in a list of names: the list's key
    key = "".join(f"[{part}]" if isinstance(part, int) else f".{part}" for part in loc)
    return ModelError(message, file=file, key=key.lstrip(".") or None)
