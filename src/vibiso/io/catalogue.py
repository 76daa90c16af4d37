"""A mount catalogue file: the parts an optimisation may choose for a group of isolators.

A catalogue is a CSV file (read by the one CSV reader,
:func:`vibiso.io.csv_table.read_csv_table`), one part per row::

    part,rated_load,stiffness_p,stiffness_q,stiffness_r,loss_factor,price
    GM-040,4000,4.0e5,1.2e5,1.2e5,0.10,18

Its columns are the schema :class:`CatalogueRow` (``docs/studies.md``): ``part`` (the
part number), ``rated_load`` (N, along p), ``stiffness_p``, ``stiffness_q``,
``stiffness_r`` (N/m along the isolator's local axes) and ``loss_factor`` are
required; ``stiffness_rp``, ``stiffness_rq``, ``stiffness_rr`` (N m/rad, default 0),
``max_deflection`` (m), ``frequency_table`` (a frequency-table CSV file, relative to
the catalogue), ``price`` and ``mass`` (kg) are optional.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated

import numpy as np
from numpy.typing import NDArray
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..errors import ModelError, did_you_mean
from ..model.frequency_table import FrequencyTable
from .csv_table import read_csv_table
from .frequency_table_csv import read_table_csv

__all__ = ["CataloguePart", "Catalogue", "CatalogueRow", "read_catalogue", "CATALOGUE_COLUMNS",
           "CATALOGUE_REQUIRED"]

_Amount = Annotated[float, Field(ge=0)]


class CatalogueRow(BaseModel):
    """One row of a catalogue: its columns, their types and ranges."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False)

    part: str = Field(min_length=1)
    rated_load: _Amount
    stiffness_p: _Amount
    stiffness_q: _Amount
    stiffness_r: _Amount
    loss_factor: _Amount
    stiffness_rp: _Amount = 0.0
    stiffness_rq: _Amount = 0.0
    stiffness_rr: _Amount = 0.0
    max_deflection: _Amount | None = None
    frequency_table: str = ""
    price: _Amount | None = None
    mass: _Amount | None = None


#: The columns a catalogue must have.
CATALOGUE_REQUIRED = tuple(name for name, f in CatalogueRow.model_fields.items()
                           if f.is_required())
#: Every column a catalogue may have.
CATALOGUE_COLUMNS = (*CATALOGUE_REQUIRED, *(name for name, f in CatalogueRow.model_fields.items()
                                            if not f.is_required()))
_AXES = ("p", "q", "r", "rp", "rq", "rr")


@dataclass(frozen=True, eq=False)
class CataloguePart:
    """One part of a catalogue.

    Attributes
    ----------
    part : str
        The part number.
    rated_load : float
        N, along the isolator's p axis.
    stiffness : (6,) ndarray
        N/m and N m/rad along and about p, q, r.
    loss_factor : float
    max_deflection, price, mass : float or None
    table : FrequencyTable or None
    table_file : str or None
        The frequency table's CSV file (absolute), for writing a model that uses it.
    """

    part: str
    rated_load: float
    stiffness: NDArray[np.float64]
    loss_factor: float
    max_deflection: float | None = None
    price: float | None = None
    mass: float | None = None
    table: FrequencyTable | None = None
    table_file: str | None = None


@dataclass(frozen=True, eq=False)
class Catalogue:
    """The parts of a catalogue file, in its order.

    Attributes
    ----------
    parts : tuple of CataloguePart
    file : str
    """

    parts: tuple[CataloguePart, ...]
    file: str

    def __len__(self) -> int:
        return len(self.parts)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.part for p in self.parts)

    def part(self, name: str) -> CataloguePart:
        """The part with part number ``name``."""
        if name not in self.names:
            raise ModelError(f'no part "{name}"{did_you_mean(name, self.names)}; the parts are '
                             f"{', '.join(self.names)}", file=self.file)
        return self.parts[self.names.index(name)]

    def subset(self, names: Sequence[str], *, key: str = "parts",
               file: str | None = None) -> Catalogue:
        """Only the parts ``names``, in that order."""
        try:
            return Catalogue(tuple(self.part(n) for n in names), self.file)
        except ModelError as err:
            raise ModelError(f"{self.file}: {err.message}", file=file, key=key) from None


def read_catalogue(path: str | Path) -> Catalogue:
    """Read a mount catalogue CSV file.

    Parameters
    ----------
    path : path

    Returns
    -------
    Catalogue

    Raises
    ------
    ModelError
        Naming the file, and the line and column of a bad value; a missing
        required column is named.
    """
    path = Path(path)
    table = read_csv_table(path, CATALOGUE_COLUMNS, required=CATALOGUE_REQUIRED)
    columns: dict[str, Sequence[object]] = {
        name: table.text(name) if CatalogueRow.model_fields[name].annotation in (str, "str")
        else table.numbers(name).tolist() for name in CATALOGUE_COLUMNS if name in table}
    rows = [_row(path, line, {name: values[n] for name, values in columns.items()})
            for n, line in enumerate(table.lines)]
    seen: set[str] = set()
    parts = []
    for row, line in zip(rows, table.lines):
        if row.part in seen:
            raise ModelError(f'line {line}: part "{row.part}" is listed twice', file=str(path))
        seen.add(row.part)
        stiffness = np.array([getattr(row, f"stiffness_{a}") for a in _AXES])
        if np.any(stiffness[:3] <= 0):
            raise ModelError(f"line {line}: part \"{row.part}\" needs a stiffness > 0 "
                             "along p, q and r", file=str(path))
        freq = table_file = None
        if row.frequency_table:
            table_file = str((path.parent / row.frequency_table).resolve())
            freq = read_table_csv(table_file, np.diag(stiffness), row.loss_factor)
        parts.append(CataloguePart(
            part=row.part, rated_load=row.rated_load, stiffness=stiffness,
            loss_factor=row.loss_factor, max_deflection=row.max_deflection, price=row.price,
            mass=row.mass, table=freq, table_file=table_file))
    return Catalogue(tuple(parts), str(path))


def _row(path: Path, line: int, values: dict[str, object]) -> CatalogueRow:
    """One row checked against :class:`CatalogueRow`, or a ModelError at its line and column."""
    try:
        return CatalogueRow.model_validate(values)
    except ValidationError as err:
        error = err.errors()[0]
        column = error["loc"][0]
        message = {"string_too_short": "an empty part number",
                   "greater_than_equal": "must be >= 0"}.get(error["type"], error["msg"])
        raise ModelError(f"line {line}, column {column}: {message}", file=str(path)) from None
