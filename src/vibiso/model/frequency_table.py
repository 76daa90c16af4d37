"""Frequency-dependent isolators: a table of dynamic stiffness and loss factor.

Real elastomeric mounts stiffen and change their loss factor with frequency.
A :class:`FrequencyTable` gives, for each of an isolator's six local axes, the
ratio of its dynamic to its static stiffness and its loss factor at a list of
frequencies.  Between the points the stiffness ratio is interpolated log-log
and the loss factor linearly in frequency; outside the table the end values
are held, with one :class:`~vibiso.errors.FrequencyTableWarning` per call.
At exactly 0 Hz the isolator has its static stiffness.
"""

from __future__ import annotations

import csv
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import coerce
from ..errors import FrequencyTableWarning, ModelError, did_you_mean

__all__ = ["FrequencyTable", "read_table_csv", "AXIS_NAMES", "complex_scaling"]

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
    frequency_hz : (n,) array_like
        Strictly increasing, > 0.
    ratio : (n,) or (n, 6) array_like
        Dynamic over static stiffness along p, q, r and about p, q, r
        (one column for all axes, or six), > 0.
    loss_factor : (n,) or (n, 6) array_like
        Loss factor, >= 0, likewise.
    source : str
        Where the table came from, for messages.
    """

    frequency_hz: NDArray[np.float64]
    ratio: NDArray[np.float64]
    loss_factor: NDArray[np.float64]
    source: str = ""

    def __post_init__(self) -> None:
        freq = coerce.as_float_array(self.frequency_hz, "frequency_hz")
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
        object.__setattr__(self, "frequency_hz", freq)
        object.__setattr__(self, "ratio", ratio)
        object.__setattr__(self, "loss_factor", loss)

    @classmethod
    def constant(cls, loss_factor: float = 0.0) -> FrequencyTable:
        """A table that changes nothing: ratio 1 and a constant loss factor."""
        return cls(frequency_hz=[1.0], ratio=[1.0], loss_factor=[loss_factor])

    def at(self, frequencies_hz: ArrayLike, name: str = "",
           warn: bool = True) -> tuple[NDArray, NDArray]:
        """``(ratio, loss_factor)``, each ``(nfreq, 6)``, at the given frequencies.

        0 Hz gives ratio 1 (the static stiffness).  Frequencies outside the
        table hold its end values, with one warning naming ``name`` unless
        ``warn`` is False (the analyses warn once per call for all their
        isolators: :func:`vibiso.engine.elements.warn_outside_tables`).
        """
        f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
        table = self.frequency_hz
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


_COLUMNS = {"frequency_hz"} | {f"{kind}_{axis}" for kind in ("ratio", "stiffness", "loss_factor")
                               for axis in AXIS_NAMES} | {"ratio", "loss_factor"}


def read_table_csv(path: str | Path, static_stiffness: NDArray[np.float64],
                   static_loss_factor: float) -> FrequencyTable:
    """Read a frequency table from a CSV file with a header row.

    Columns: ``frequency_hz``; then either ``ratio`` (all axes) or
    ``ratio_p`` ... ``ratio_rr``, or absolute ``stiffness_p`` ...
    ``stiffness_rr`` (N/m, N m/rad; divided by the static stiffness); and
    ``loss_factor`` or ``loss_factor_p`` ... ``loss_factor_rr``.  An axis
    left out keeps ratio 1 and the isolator's own loss factor.

    Parameters
    ----------
    path : path
    static_stiffness : (6, 6) ndarray
        The isolator's local stiffness, for absolute stiffness columns.
    static_loss_factor : float
        For loss-factor columns left out.
    """
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = [row for row in csv.reader(handle) if row and any(cell.strip() for cell in row)]
    except OSError as err:
        raise ModelError(f"cannot read the frequency table {path}: {err.strerror}",
                         key="file") from None
    if len(rows) < 2:
        raise ModelError(f"{path}: expected a header row and at least one row of numbers",
                         key="file")
    header = [cell.strip() for cell in rows[0]]
    for name in header:
        if name not in _COLUMNS:
            raise ModelError(f"{path}: unknown column \"{name}\"{did_you_mean(name, _COLUMNS)}; "
                             "columns are frequency_hz, ratio[_p ... _rr], stiffness_p ... "
                             "stiffness_rr, loss_factor[_p ... _rr]", key="file")
    try:
        values = np.array([[float(cell) for cell in row] for row in rows[1:]])
    except ValueError as err:
        raise ModelError(f"{path}: {err}", key="file") from None
    if values.shape[1] != len(header):
        raise ModelError(f"{path}: every row needs {len(header)} values", key="file")
    column = dict(zip(header, values.T))
    if "frequency_hz" not in column:
        raise ModelError(f"{path}: no frequency_hz column", key="file")
    n = len(values)
    ratio, loss = np.ones((n, 6)), np.full((n, 6), static_loss_factor)
    if "ratio" in column:
        ratio[:] = column["ratio"][:, None]
    if "loss_factor" in column:
        loss[:] = column["loss_factor"][:, None]
    diagonal = np.diag(static_stiffness)
    for a, axis in enumerate(AXIS_NAMES):
        if f"ratio_{axis}" in column:
            ratio[:, a] = column[f"ratio_{axis}"]
        if f"stiffness_{axis}" in column:
            if diagonal[a] <= 0:
                raise ModelError(f"{path}: stiffness_{axis} needs a static stiffness > 0 along "
                                 "that axis to divide by", key="file")
            ratio[:, a] = column[f"stiffness_{axis}"] / diagonal[a]
        if f"loss_factor_{axis}" in column:
            loss[:, a] = column[f"loss_factor_{axis}"]
    try:
        return FrequencyTable(frequency_hz=column["frequency_hz"], ratio=ratio, loss_factor=loss,
                              source=str(path))
    except ModelError as err:
        raise ModelError(f"{path}: {err.message}", key="file") from None
