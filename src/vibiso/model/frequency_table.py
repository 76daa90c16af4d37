"""Frequency-dependent isolators: a table of dynamic stiffness and loss factor.

Real elastomeric mounts stiffen and change their loss factor with frequency.
A :class:`FrequencyTable` gives, for each of an isolator's six local axes, the
ratio of its dynamic to its static stiffness and its loss factor at a list of
frequencies.  Between the points the stiffness ratio is interpolated log-log
and the loss factor linearly in frequency; outside the table the end values
are held, with one :class:`~vibiso.errors.FrequencyTableWarning` per call.
At exactly 0 Hz the isolator has its static stiffness.  Tables in CSV files
are read by :func:`vibiso.io.frequency_table_csv.read_table_csv`.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import FrequencyTableWarning, ModelError
from . import coerce

__all__ = ["FrequencyTable", "AXIS_NAMES", "complex_scaling"]

#: The local axes of a table's columns: along p, q, r, then about p, q, r.
AXIS_NAMES = ("p", "q", "r", "rp", "rq", "rr")


def _per_axis(value: object, key: str, rows: int) -> NDArray[np.float64]:
    """n values (the same for every axis) or n x 6, as an (n, 6) array."""
    arr = coerce.as_float_array(value, key)
    if arr.shape == (rows,):
        return np.repeat(arr[:, None], 6, axis=1)
    if arr.shape == (rows, 6):
        return arr
    raise ModelError(f"expected {rows} values (one per frequency, for all six axes) or "
                     f"{rows} rows of 6 (one per axis), got shape {arr.shape}", key=key)


@dataclass(frozen=True, eq=False)
class FrequencyTable:
    """Dynamic stiffness ratio and loss factor of an isolator against frequency.

    Parameters
    ----------
    frequencies_hz : (n,) array_like
        Strictly increasing, > 0.  (The model file's key is ``frequency_hz``;
        its error messages name that key.)
    ratio : (n,) or (n, 6) array_like
        Dynamic over static stiffness along p, q, r and about p, q, r
        (one column for all axes, or six), > 0.
    loss_factor : (n,) or (n, 6) array_like
        Loss factor, >= 0, likewise.
    source : str
        Where the table came from, for messages.
    """

    frequencies_hz: NDArray[np.float64]
    ratio: NDArray[np.float64]
    loss_factor: NDArray[np.float64]
    source: str = ""

    if TYPE_CHECKING:
        # What the constructor accepts; __post_init__ coerces to the stored types above.
        def __init__(self, frequencies_hz: ArrayLike, ratio: ArrayLike, loss_factor: ArrayLike,
                     source: str = "") -> None: ...

    def __post_init__(self) -> None:
        freq = coerce.as_float_array(self.frequencies_hz, "frequency_hz")
        if freq.ndim != 1 or freq.size == 0:
            raise ModelError("expected a list of frequencies", key="frequency_hz")
        if freq[0] <= 0 or np.any(np.diff(freq) <= 0):
            raise ModelError("frequencies must be > 0 Hz and strictly increasing",
                             key="frequency_hz")
        ratio = _per_axis(self.ratio, "stiffness_ratio", len(freq))
        if np.any(ratio <= 0):
            raise ModelError("stiffness ratios must be > 0", key="stiffness_ratio")
        loss = _per_axis(self.loss_factor, "loss_factor", len(freq))
        if np.any(loss < 0):
            raise ModelError("loss factors must be >= 0", key="loss_factor")
        object.__setattr__(self, "frequencies_hz", freq)
        object.__setattr__(self, "ratio", ratio)
        object.__setattr__(self, "loss_factor", loss)

    @classmethod
    def constant(cls, loss_factor: float = 0.0) -> FrequencyTable:
        """A table that changes nothing: ratio 1 and a constant loss factor."""
        return cls(frequencies_hz=[1.0], ratio=[1.0], loss_factor=[loss_factor])

    def at(self, frequencies_hz: ArrayLike, name: str = "",
           warn: bool = True) -> tuple[NDArray, NDArray]:
        """``(ratio, loss_factor)``, each ``(nfreq, 6)``, at the given frequencies.

        0 Hz gives ratio 1 (the static stiffness).  Frequencies outside the
        table hold its end values, with one warning naming ``name`` unless
        ``warn`` is False (the analyses warn once per call for all their
        isolators: :func:`vibiso.engine.elements.warn_outside_tables`).
        """
        f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
        table = self.frequencies_hz
        outside = (f > 0) & ((f < table[0]) | (f > table[-1]))
        if warn and outside.any():
            warnings.warn(
                f"{name or 'an isolator'}: {int(outside.sum())} of {len(f)} frequencies are "
                f"outside its frequency table ({table[0]:g} to {table[-1]:g} Hz"
                f"{', ' + self.source if self.source else ''}); the end values are held",
                FrequencyTableWarning, stacklevel=3)
        clipped = np.clip(np.where(f > 0, f, table[0]), table[0], table[-1])
        log_f, log_table = np.log(clipped), np.log(table)
        ratio = np.column_stack([np.exp(np.interp(log_f, log_table, np.log(self.ratio[:, a])))
                                 for a in range(6)])
        loss = np.column_stack([np.interp(clipped, table, self.loss_factor[:, a])
                                for a in range(6)])
        ratio[f == 0] = 1.0
        return ratio, loss


def complex_scaling(ratio: NDArray[np.float64], loss: NDArray[np.float64],
                    omega: NDArray[np.float64]) -> NDArray[np.complex128]:
    """``(nfreq, 6, 6)`` factors that turn a local stiffness into its complex dynamic one.

    With ``c_i = r_i (1 + i eta_i sign(w))`` per axis, entry (i, j) is
    ``c_i`` on the diagonal and ``sqrt(c_i c_j)`` off it: for a diagonal
    stiffness that is ``k_i r_i (1 + i eta_i)``, and for a full 6x6 matrix it
    is the congruence ``S K S`` with ``S = diag(sqrt(c))``, so symmetry and
    definiteness are kept.
    """
    c = ratio * (1 + 1j * loss * np.sign(omega)[:, None])
    out = np.sqrt(c[:, :, None] * c[:, None, :])
    idx = np.arange(6)
    out[:, idx, idx] = c
    return out
