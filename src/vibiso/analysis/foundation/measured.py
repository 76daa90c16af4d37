"""A measured (tabulated) foundation: receptance against frequency, interpolated.

The table is ``(nfreq, n, n)`` receptance at a strictly increasing grid of
frequencies; between them the real and imaginary parts of each entry are
interpolated linearly in frequency, and outside them there is no value.
Mobility and accelerance are turned into receptance on the way in
(:func:`vibiso.model.foundation.to_receptance`).  The files such tables come from are read in
:mod:`vibiso.io.foundation_csv` and :mod:`vibiso.io.foundation_uff`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...errors import AnalysisError
from ...model.foundation import check_receptance_table

__all__ = ["MeasuredReceptance"]

#: Relative slack allowed when a frequency is compared with a table's ends.
RANGE_SLACK = 1e-9


@dataclass(frozen=True, eq=False)
class MeasuredReceptance:
    """A tabulated receptance: the foundation model of measured or computed FRFs.

    Parameters
    ----------
    frequencies_hz : (nfreq,) array_like
        Strictly increasing, >= 0.
    receptance : (nfreq, n, n) array_like of complex
        Finite; ``n = dofs * npoints``.
    dofs : {3, 6}
        DOFs per point.
    source : str
        Where the table came from, for messages.
    """

    frequencies_hz: NDArray[np.float64]
    receptance: NDArray[np.complex128]
    dofs: int
    source: str = ""

    def __post_init__(self) -> None:
        freq, values = check_receptance_table(self.frequencies_hz, self.receptance, self.dofs)
        object.__setattr__(self, "frequencies_hz", freq)
        object.__setattr__(self, "receptance", values)

    @property
    def npoints(self) -> int:
        """Number of points, ``n / dofs``."""
        return self.receptance.shape[1] // self.dofs

    def receptance_at(self, frequencies_hz: ArrayLike) -> NDArray[np.complex128]:
        """``(nfreq, n, n)``, interpolated linearly in frequency; an
        :class:`~vibiso.errors.AnalysisError` outside the table."""
        f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
        table = self.frequencies_hz
        slack = RANGE_SLACK * max(table[-1], 1.0)
        outside = (f < table[0] - slack) | (f > table[-1] + slack)
        if outside.any():
            raise AnalysisError(
                f"the foundation{' (' + self.source + ')' if self.source else ''} has data from "
                f"{table[0]:g} to {table[-1]:g} Hz; {int(outside.sum())} of {len(f)} "
                f"frequencies are outside (e.g. {f[outside][0]:g} Hz)")
        n = self.receptance.shape[1]
        if len(table) == 1:
            return np.broadcast_to(self.receptance, (len(f), n, n)).copy()
        clipped = np.clip(f, table[0], table[-1])
        # linear in frequency on the real and imaginary parts, entry by entry
        hi = np.clip(np.searchsorted(table, clipped, side="right"), 1, len(table) - 1)
        lo = hi - 1
        t = ((clipped - table[lo]) / (table[hi] - table[lo]))[:, None, None]
        return (1 - t) * self.receptance[lo] + t * self.receptance[hi]
