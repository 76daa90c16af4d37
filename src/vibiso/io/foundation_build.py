"""The model file's ``[foundation]`` table, checked and built.

:func:`vibiso.load` calls :func:`build_foundation` so that every mistake in
the table (an unknown type, a missing or foreign key, a bad value, a missing
or unreadable file) fails the load like a mistake anywhere else;
:func:`vibiso.io.load_foundation` returns the built foundation.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..analysis.foundation.plate import plate_foundation
from ..analysis.foundation.springs import springs_foundation
from ..errors import ModelError, did_you_mean
from ..model.foundation import FRF_KINDS, Foundation
from .foundation_csv import read_foundation_csv
from .foundation_uff import read_foundation_uff, uff_available
from .schema import (
    FOUNDATION_ENTRIES,
    CsvFoundationEntry,
    FoundationEntry,
    SpringsFoundationEntry,
    UffFoundationEntry,
)

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["build_foundation", "FOUNDATION_TYPES"]

#: The keys each foundation type takes, besides ``type``; the first ones listed are
#: required (the schema's classes, :data:`vibiso.io.schema.FOUNDATION_ENTRIES`, check them).
FOUNDATION_TYPES = {
    kind: (tuple(k for k, f in entry.model_fields.items() if k != "type" and f.is_required()),
           tuple(k for k, f in entry.model_fields.items() if not f.is_required()))
    for kind, entry in FOUNDATION_ENTRIES.items()}


def build_foundation(entry: FoundationEntry, system: System, base: Path,
                     file: str | None = None) -> Foundation | None:
    """The Foundation of a ``[foundation]`` table (its keys checked by the schema), or a
    located ModelError.

    Parameters
    ----------
    entry : FoundationEntry
        The validated schema entry.
    system : System
        The model's system: its grounded isolators are the default points.
    base : Path
        The folder files are found in (the model file's).
    file : str, optional
        The model file, for messages.

    Returns
    -------
    Foundation or None
        None only for a UFF file when pyuff is not installed: the table's
        keys and the file's presence are checked, its content is not read.

    Raises
    ------
    ModelError
        At ``foundation.<key>`` of ``file``; a mistake inside a CSV or UFF
        file is at ``foundation.file``, its message starting with that
        file's path.
    """
    try:
        return _build(entry, system, base)
    except ModelError as err:
        if err.file is not None and err.file != file:  # inside the file the table names
            key = "foundation.file" if err.key is None else f"foundation.{err.key}"
            raise ModelError(f"{err.file}: {err.message}", file=file, key=key) from None
        key = f"foundation.{err.key}" if err.key else "foundation"
        raise ModelError(err.message, file=file, key=key) from None


def _build(entry: FoundationEntry, system: System, base: Path) -> Foundation | None:
    positions = entry.positions
    if isinstance(entry, (CsvFoundationEntry, UffFoundationEntry)):
        return _from_file(entry, base)
    if positions is not None and entry.points is not None:
        raise ModelError("give points (isolator names) or positions (point name = [x, y, z]), "
                         "not both", key="points")
    if positions is not None:
        points, coordinates = list(positions), list(positions.values())
    else:
        points = entry.points or [iso.name for iso in system.isolators if iso.grounded]
        coordinates = None
        if not points:
            raise ModelError("the model has no grounded isolator to stand on the foundation; "
                             "give points or positions", key="points")
    if isinstance(entry, SpringsFoundationEntry):
        return springs_foundation(points, entry.stiffness, _or(entry.loss_factor, 0.0),
                                  positions=coordinates)
    if entry.coupled and coordinates is None:
        # the transfer terms need distances: the named isolators' ground points
        where = {iso.name: iso.point_b for iso in system.isolators if iso.grounded}
        unknown = [name for name in points if name not in where]
        if unknown:
            raise ModelError(f"a coupled plate needs the points' positions; {', '.join(unknown)} "
                             "are no grounded isolators: give positions", key="points")
        coordinates = [where[name] for name in points]
    return plate_foundation(points, entry.thickness, entry.youngs_modulus,
                                     entry.density, _or(entry.poisson_ratio, 0.3),
                                     normal=_or(entry.normal, (0.0, 0.0, 1.0)),
                                     coupled=bool(entry.coupled), positions=coordinates)


def _from_file(entry: CsvFoundationEntry | UffFoundationEntry, base: Path) -> Foundation | None:
    if entry.kind is not None and entry.kind not in FRF_KINDS:
        raise ModelError(f'unknown kind "{entry.kind}"{did_you_mean(entry.kind, FRF_KINDS)}; '
                         f"use one of {', '.join(FRF_KINDS)}", key="kind")
    if entry.dofs is not None and entry.dofs not in (3, 6):
        raise ModelError(f"expected 3 or 6 DOFs per point, got {entry.dofs}", key="dofs")
    path = base / entry.file
    if isinstance(entry, CsvFoundationEntry):
        return read_foundation_csv(path, entry.kind or "receptance", entry.positions,
                                   entry.dofs)
    try:
        nodes = {int(node): label for node, label in entry.nodes.items()}
    except ValueError:
        raise ModelError("node numbers must be whole numbers, e.g. \"101\" = \"I1\"",
                         key="nodes") from None
    if not uff_available():
        if not path.is_file():
            raise ModelError("cannot read the file: no such file", file=str(path))
        return None
    return read_foundation_uff(path, nodes, entry.kind, entry.positions, entry.dofs)


def _or(value: Any, default: Any) -> Any:
    return default if value is None else value
