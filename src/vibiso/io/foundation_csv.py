"""A foundation's FRF matrix from a CSV file in long format.

One row per matrix entry and frequency, under the header
``frequency_hz,row,col,re,im`` (any order); read by the one CSV reader,
:func:`vibiso.io.csv_table.read_csv_table`.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ModelError
from ..model.foundation import Foundation
from ..model.labels import DOF_NAMES, split_label
from .csv_table import read_csv_table
from .foundation_entries import foundation_from_entries

__all__ = ["read_foundation_csv", "FOUNDATION_CSV_COLUMNS"]

#: The columns of a foundation CSV file, all required.
FOUNDATION_CSV_COLUMNS = ("frequency_hz", "row", "col", "re", "im")


def _dof(label: str, column: str, path: Path, line: int) -> tuple[str, int]:
    point, dof = split_label(label)
    if not point or dof not in DOF_NAMES:
        raise ModelError(f'line {line}, column {column}: "{label}" is not <point>.<dof> with a '
                         f"dof of {', '.join(DOF_NAMES)}", file=str(path))
    return point, DOF_NAMES.index(dof)


def read_foundation_csv(path: str | Path, kind: str = "receptance",
                        positions: Mapping[str, ArrayLike] | None = None,
                        dofs: int | None = None) -> Foundation:
    """Read a foundation's FRF matrix from a CSV file in long format.

    A header row ``frequency_hz,row,col,re,im`` (any order), then one row
    per matrix entry and frequency: ``row`` and ``col`` are
    ``<point>.<dof>`` (``I1.z``, ``P3.rx``), ``re`` and ``im`` the complex
    value.  Every entry must be given at the same frequencies, in increasing
    order down the file; entries not listed are zero (no reciprocity is
    assumed), and every point needs its driving-point entries in all its
    directions (0 for a rigid one).

    Parameters
    ----------
    path : path
    kind : {"receptance", "mobility", "accelerance"}
        What the values are; they are turned into receptances.
    positions : mapping of str to (3,), optional
        Where the points are; without, the points are grounded isolators' names.
    dofs : {3, 6}, optional
        DOFs per point; default 6 if any rotation appears, else 3.

    Returns
    -------
    Foundation
        A table (:class:`~vibiso.analysis.foundation.measured.MeasuredReceptance`).
    """
    path = Path(path)
    table = read_csv_table(path, FOUNDATION_CSV_COLUMNS, required=FOUNDATION_CSV_COLUMNS)
    freq = table.numbers("frequency_hz")
    values = table.numbers("re") + 1j * table.numbers("im")
    raw: dict[tuple, tuple[list[float], list[complex], list[int]]] = {}
    for n, (row, col, line) in enumerate(zip(table.text("row"), table.text("col"),
                                             table.lines)):
        key = (_dof(row, "row", path, line), _dof(col, "col", path, line))
        freqs, entry, lines = raw.setdefault(key, ([], [], []))
        if freqs and freq[n] <= freqs[-1]:
            raise ModelError(f"line {line}: {freq[n]:g} Hz after {freqs[-1]:g} Hz for the "
                             f"same entry: the frequencies must increase down the file for "
                             f"each entry ({row}/{col}, after line {lines[-1]})",
                             file=str(path))
        freqs.append(freq[n])
        entry.append(values[n])
        lines.append(line)
    entries = {key: (np.array(f), np.array(v)) for key, (f, v, _) in raw.items()}
    return foundation_from_entries(entries, kind, str(path), positions, dofs)
