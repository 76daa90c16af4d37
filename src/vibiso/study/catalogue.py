"""What a study does with a mount catalogue's parts: put one into an isolator, or into a
model file's isolator entry.

The catalogue file, its schema and :func:`read_catalogue` are :mod:`vibiso.io.catalogue`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..io.catalogue import CataloguePart
from ..model.system import Isolator

__all__ = ["apply_part", "part_entry"]


def apply_part(isolator: Isolator, part: CataloguePart) -> Isolator:
    """``isolator`` with the stiffness, loss factor, ratings and table of ``part``."""
    return dataclasses.replace(
        isolator, stiffness=np.diag(part.stiffness), loss_factor=part.loss_factor,
        rated_load=part.rated_load, table=part.table,
        max_deflection=part.max_deflection if part.max_deflection is not None
        else isolator.max_deflection)


def part_entry(entry: dict, part: CataloguePart, prefix: str = "") -> None:
    """Put ``part`` into a model file's isolator ``entry`` (``prefix = "lower_"`` for the
    lower spring of a two-stage isolator), as :func:`apply_part` puts it into an Isolator."""
    entry[f"{prefix}stiffness"] = [float(v) for v in part.stiffness]
    entry[f"{prefix}loss_factor"] = part.loss_factor
    entry[f"{prefix}rated_load"] = part.rated_load
    if part.max_deflection is not None:
        entry[f"{prefix}max_deflection"] = part.max_deflection
    entry.pop(f"{prefix}frequency_table", None)
    if part.table_file is not None:
        entry[f"{prefix}frequency_table"] = {"file": part.table_file}
