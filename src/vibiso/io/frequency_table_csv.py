"""An isolator's frequency table from a CSV file (``frequency_table = { file = ... }``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..errors import ModelError
from ..model.frequency_table import AXIS_NAMES, FrequencyTable
from .csv_table import read_csv_table

__all__ = ["read_table_csv", "TABLE_COLUMNS"]

#: The columns a frequency-table CSV file may have.
TABLE_COLUMNS = ("frequency_hz", "ratio", "loss_factor",
                 *(f"{kind}_{axis}" for kind in ("ratio", "stiffness", "loss_factor")
                   for axis in AXIS_NAMES))
_DESCRIBE = ("frequency_hz, ratio[_p ... _rr], stiffness_p ... stiffness_rr, "
             "loss_factor[_p ... _rr]")


def read_table_csv(path: str | Path, static_stiffness: NDArray[np.float64],
                   static_loss_factor: float) -> FrequencyTable:
    """Read a frequency table from a CSV file with a header row.

    Columns: ``frequency_hz``; then either ``ratio`` (all axes) or
    ``ratio_p`` ... ``ratio_rr``, or absolute ``stiffness_p`` ...
    ``stiffness_rr`` (N/m, N m/rad; divided by the static stiffness); and
    ``loss_factor`` or ``loss_factor_p`` ... ``loss_factor_rr``.  An axis
    left out keeps ratio 1 and the isolator's own loss factor.  The file is
    read by :func:`vibiso.io.csv_table.read_csv_table`.

    Parameters
    ----------
    path : path
    static_stiffness : (6, 6) ndarray
        The isolator's local stiffness, for absolute stiffness columns.
    static_loss_factor : float
        For loss-factor columns left out.

    Raises
    ------
    ModelError
        At the key ``file``, its message starting with the CSV file's path
        (the model file and element are added by the loader).
    """
    try:
        return _read(Path(path), static_stiffness, static_loss_factor)
    except ModelError as err:
        where = err.file or str(path)
        detail = f"{err.key}: {err.message}" if err.key else err.message
        if err.message.startswith("cannot read the CSV file"):
            detail = f"cannot read the frequency table {where}: " \
                     f"{err.message.partition(': ')[2]}"
            raise ModelError(detail, key="file") from None
        raise ModelError(f"{where}: {detail}", key="file") from None


def _read(path: Path, static_stiffness: NDArray[np.float64],
          static_loss_factor: float) -> FrequencyTable:
    table = read_csv_table(path, TABLE_COLUMNS, required=("frequency_hz",), describe=_DESCRIBE)
    column = {name: table.numbers(name) for name in table.header}
    n = len(table.rows)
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
                raise ModelError(f"stiffness_{axis} needs a static stiffness > 0 along that "
                                 f"axis to divide by; give ratio_{axis}", file=str(path))
            ratio[:, a] = column[f"stiffness_{axis}"] / diagonal[a]
        if f"loss_factor_{axis}" in column:
            loss[:, a] = column[f"loss_factor_{axis}"]
    try:
        return FrequencyTable(frequencies_hz=column["frequency_hz"], ratio=ratio, loss_factor=loss,
                              source=str(path))
    except ModelError as err:
        raise ModelError(err.message, file=str(path)) from None
