"""A measured :class:`~vibiso.model.foundation.Foundation` from FRF entries.

The CSV and UFF readers (:mod:`.foundation_csv`, :mod:`.foundation_uff`) each
turn a file into matrix entries ``((point, dof), (point, dof)) -> (frequencies,
values)``; :func:`foundation_from_entries` checks them and builds the table.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ModelError
from ..model import coerce
from ..model.foundation import POINT_DOFS, Foundation, to_receptance
from ..model.labels import DOF_NAMES

__all__ = ["foundation_from_entries", "Entries"]

#: ``((point, dof index), (point, dof index)) -> (frequencies_hz, complex values)``.
Entries = dict[tuple[tuple[str, int], tuple[str, int]],
               tuple[NDArray[np.float64], NDArray[np.complex128]]]


def _label(key: tuple[tuple[str, int], tuple[str, int]]) -> str:
    return "/".join(f"{p}.{DOF_NAMES[d]}" for p, d in key)


def foundation_from_entries(entries: Entries, kind: str, source: str,
                            positions: Mapping[str, ArrayLike] | None,
                            dofs: int | None) -> Foundation:
    """A tabulated Foundation from its matrix entries.

    Parameters
    ----------
    entries : Entries
        Every entry at the same strictly increasing frequencies; the points
        in order of first appearance; entries not given are zero.
    kind : {"receptance", "mobility", "accelerance"}
    source : str
        The file, for messages.
    positions : mapping of str to (3,), optional
        Where the points are.
    dofs : {3, 6}, optional
        DOFs per point; default 6 if a rotation appears, else 3.
    """
    if not entries:
        raise ModelError("no FRF entries", file=source)
    points: list[str] = []
    for row, col in entries:
        for point, _ in (row, col):
            if point not in points:
                points.append(point)
    used = max(dof for pair in entries for _, dof in pair)
    if dofs is not None and dofs not in POINT_DOFS:
        raise ModelError(f"expected 3 or 6 DOFs per point, got {dofs!r}", key="dofs")
    dofs = dofs if dofs is not None else (6 if used >= 3 else 3)
    if used >= dofs:
        raise ModelError(f"a rotation ({DOF_NAMES[used]}) is given but the foundation "
                         f"has {dofs} DOFs per point", file=source)
    first_key, (freq, _) = next(iter(entries.items()))
    for key, (f, _) in entries.items():
        if f.shape != freq.shape or not np.allclose(f, freq, rtol=1e-9, atol=0):
            raise ModelError(f"the entry {_label(key)} has {f.size} frequencies "
                             f"({f.min():g} to {f.max():g} Hz), not those of {_label(first_key)} "
                             f"({freq.size}, {freq.min():g} to {freq.max():g} Hz): every entry "
                             "needs the same frequencies", file=source)
    if np.any(np.diff(freq) <= 0):
        raise ModelError("the frequencies must increase strictly", file=source)
    if freq[0] < 0:
        raise ModelError(f"the frequencies must be >= 0 Hz, got {freq[0]:g}", file=source)
    size = dofs * len(points)
    matrix = np.zeros((len(freq), size, size), dtype=complex)
    for (row, col), (_, values) in entries.items():
        matrix[:, dofs * points.index(row[0]) + row[1],
               dofs * points.index(col[0]) + col[1]] = values
    missing = [f"{p}.{d}" for p in points for j, d in enumerate(POINT_DOFS[dofs])
               if ((p, j), (p, j)) not in entries]
    if missing:
        raise ModelError(f"no diagonal (driving-point) entry for {', '.join(missing)}; "
                         "give 0 for a direction in which the foundation is rigid", file=source)
    pos = None
    if positions is not None:
        absent = [p for p in points if p not in positions]
        if absent:
            raise ModelError(f"no position for the points {', '.join(absent)} of {source}; "
                             f"positions has {', '.join(positions) or 'none'}", key="positions")
        pos = np.array([coerce.as_vector(positions[p], f"positions.{p}") for p in points])
    return Foundation(points=tuple(points), dofs=dofs, frequencies_hz=freq,
                      receptance=to_receptance(matrix, freq, kind, source), positions=pos,
                      source=source)
