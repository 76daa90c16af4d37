"""The model file's schema: which keys exist, which are required, their types.

It checks structure only (unknown and missing keys, strings versus numbers,
finite scalars); the physics of the values (array shapes, positive mass,
valid inertia and orientation) is checked once, by the core types in
:mod:`vibiso.model.system`, whichever way a model is built.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag

from ..model.units import GRAVITY

__all__ = ["ModelFile", "BodyEntry", "IsolatorEntry", "OrientationEntry", "AxesEntry",
           "IntermediateEntry", "LoadCaseEntry", "ForcingEntry", "FrequencyTableEntry",
           "FoundationEntry", "PointLoadEntry", "PointEntry", "ShockEntry",
           "FOUNDATION_ENTRIES", "SpringsFoundationEntry", "PlateFoundationEntry",
           "CsvFoundationEntry", "UffFoundationEntry", "PulseShockEntry", "RecordShockEntry"]


class _Entry(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False)


class BodyEntry(_Entry):
    name: str
    mass: float
    inertia: list[Any]
    cog: list[Any] = Field(default_factory=lambda: [0.0, 0.0, 0.0])


class AxesEntry(_Entry):
    p: list[Any]
    q: list[Any]


class OrientationEntry(_Entry):
    rotations_deg: list[Any] | None = None
    axes: AxesEntry | None = None
    matrix: list[Any] | None = None


class IntermediateEntry(_Entry):
    mass: float
    inertia: list[Any]
    cog: list[Any] | None = None


class FrequencyTableEntry(_Entry):
    file: str | None = None
    frequency_hz: list[Any] | None = None
    stiffness_ratio: list[Any] | None = None
    stiffness: list[Any] | None = None
    loss_factor: list[Any] | None = None


class IsolatorEntry(_Entry):
    name: str
    body_a: str
    point_a: list[Any]
    body_b: str = "ground"
    point_b: list[Any] | None = None
    stiffness: list[Any]
    orientation: OrientationEntry | None = None
    loss_factor: float = 0.0
    damping: list[Any] | None = None
    intermediate: IntermediateEntry | None = None
    lower_stiffness: list[Any] | None = None
    lower_loss_factor: float | None = None
    lower_damping: list[Any] | None = None
    rated_load: float | None = None
    max_deflection: float | None = None
    lower_rated_load: float | None = None
    lower_max_deflection: float | None = None
    frequency_table: FrequencyTableEntry | None = None
    lower_frequency_table: FrequencyTableEntry | None = None
    formulation: str = "paper"
    elastic_centre: list[Any] | None = None
    max_shock_deflection: float | list[Any] | None = None
    lower_max_shock_deflection: float | list[Any] | None = None


class LoadCaseEntry(_Entry):
    name: str
    acceleration: list[Any] = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    loads: dict[str, float] = Field(default_factory=dict)
    gravity: bool = True


class PointLoadEntry(_Entry):
    body: str
    point: list[Any]
    direction: list[Any]
    kind: str = "force"


class ForcingEntry(_Entry):
    name: str
    frequency_hz: float | None = None
    rpm: float | None = None
    order: float | None = None
    input: str | dict[str, float] | None = None
    load: PointLoadEntry | None = None
    amplitude: float = 1.0
    band: list[Any] | None = None


class _FoundationEntry(_Entry):
    """A ``[foundation]`` table: its ``type`` picks the class, whose keys alone it takes."""


class SpringsFoundationEntry(_FoundationEntry):
    type: Literal["springs"]
    stiffness: list[Any]
    loss_factor: float | None = None
    points: list[Any] | None = None
    positions: dict[str, Any] | None = None


class PlateFoundationEntry(_FoundationEntry):
    type: Literal["infinite_plate"]
    thickness: float
    youngs_modulus: float
    density: float
    poisson_ratio: float | None = None
    normal: list[Any] | None = None
    coupled: bool | None = None
    points: list[Any] | None = None
    positions: dict[str, Any] | None = None


class CsvFoundationEntry(_FoundationEntry):
    type: Literal["csv"]
    file: str
    kind: str | None = None
    positions: dict[str, Any] | None = None
    dofs: int | None = None


class UffFoundationEntry(_FoundationEntry):
    type: Literal["uff"]
    file: str
    nodes: dict[str, str]
    kind: str | None = None
    positions: dict[str, Any] | None = None
    dofs: int | None = None


#: The ``[foundation]`` classes by ``type``.
FOUNDATION_ENTRIES: dict[str, type[_FoundationEntry]] = {
    "springs": SpringsFoundationEntry, "infinite_plate": PlateFoundationEntry,
    "csv": CsvFoundationEntry, "uff": UffFoundationEntry}


def _key_of(key: str) -> Callable[[Any], Any]:
    """A union's discriminator: the value of ``key`` in a table (or on a parsed entry)."""
    def tag(value: Any) -> Any:
        found = value.get(key) if isinstance(value, Mapping) else getattr(value, key, None)
        return found if isinstance(found, str) else None if found is None else repr(found)
    return tag


#: A ``[foundation]`` table, one of :data:`FOUNDATION_ENTRIES` by its ``type``.
FoundationEntry = Annotated[
    Annotated[SpringsFoundationEntry, Tag("springs")]
    | Annotated[PlateFoundationEntry, Tag("infinite_plate")]
    | Annotated[CsvFoundationEntry, Tag("csv")]
    | Annotated[UffFoundationEntry, Tag("uff")],
    Discriminator(_key_of("type"))]


class ModelFile(_Entry):
    name: str = ""
    bodies: list[BodyEntry] = Field(min_length=1)
    isolators: list[IsolatorEntry] = Field(default_factory=list)
    gravity: list[Any] = Field(default_factory=lambda: [0.0, 0.0, -GRAVITY])
    load_cases: list[LoadCaseEntry] = Field(default_factory=list)
    forcing: list[ForcingEntry] = Field(default_factory=list)
    foundation: FoundationEntry | None = None
    # Named numbers that the file's other numbers may be expressions of
    # (vibiso.io.parametrised evaluates them before this schema sees the file).
    parameters: dict[str, float] = Field(default_factory=dict)
    points: list[PointEntry] = Field(default_factory=list)
    shock: list[ShockEntry] = Field(default_factory=list)


# --- shock (issue 11): named points with their sway space, and the [[shock]] cases ---

class PointEntry(_Entry):
    name: str
    body: str
    position: list[Any]
    sway_space: float | list[Any] | None = None


class _ShockEntry(_Entry):
    name: str
    direction: str | list[Any] = "z"
    about: list[Any] | None = None
    end_s: float | None = None
    time_step_s: float | None = None


class PulseShockEntry(_ShockEntry):
    """A ``[[shock]]`` case that is a pulse: its shape and its own keys."""

    pulse: str
    peak_g: float
    duration_s: float
    rise_s: float | None = None
    fall_s: float | None = None
    second_peak_g: float | None = None
    second_duration_s: float | None = None


class RecordShockEntry(_ShockEntry):
    """A ``[[shock]]`` case that is a record: a CSV file of its acceleration."""

    record: str


def _shock_kind(value: Any) -> str | None:
    """``"pulse"`` or ``"record"``, whichever key the case has; None for both or neither."""
    if isinstance(value, Mapping):
        keys = {"pulse", "record"} & set(value)
    else:
        keys = {"pulse" if isinstance(value, PulseShockEntry) else "record"}
    return keys.pop() if len(keys) == 1 else None


#: A ``[[shock]]`` case: a pulse or a record, by the key it has.
ShockEntry = Annotated[Annotated[PulseShockEntry, Tag("pulse")]
                       | Annotated[RecordShockEntry, Tag("record")],
                       Discriminator(_shock_kind)]


ModelFile.model_rebuild()
