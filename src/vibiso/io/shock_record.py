"""A measured shock record from a CSV file: a time column and an acceleration column.

The header names one time column, ``time_s`` or ``time_ms``, and one
acceleration column, ``acceleration_g`` (in g, :data:`vibiso.model.units.GRAVITY`)
or ``acceleration_m_s2``.  The file is read by the one CSV reader,
:func:`vibiso.io.csv_table.read_csv_table`, so an unreadable file, an unknown
column or a row that is not a number is refused with the file, line and
column named; here the times must increase from row to row.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import ModelError
from ..model.pulses import Record
from ..model.units import GRAVITY
from .csv_table import read_csv_table

__all__ = ["RECORD_COLUMNS", "read_record"]

#: The columns a record's CSV file may have: one time and one acceleration column.
RECORD_COLUMNS = ("time_s", "time_ms", "acceleration_g", "acceleration_m_s2")
_TIME = {"time_s": 1.0, "time_ms": 1e-3}
_ACCELERATION = {"acceleration_g": GRAVITY, "acceleration_m_s2": 1.0}
_DESCRIBE = "time_s or time_ms, and acceleration_g or acceleration_m_s2"


def read_record(path: str | Path) -> Record:
    """Read a shock record (foundation acceleration against time) from a CSV file.

    Parameters
    ----------
    path : path
        A CSV file with a header row (see the module's description); at
        least two rows of values, times strictly increasing.

    Returns
    -------
    Record
        Times in s, acceleration in m/s^2, ``source`` the file's path.

    Raises
    ------
    ModelError
        Naming the file (``file``), and the line and column of a bad value.
    """
    path = Path(path)
    table = read_csv_table(path, RECORD_COLUMNS, describe=_DESCRIBE)
    for group in (_TIME, _ACCELERATION):
        given = [name for name in table.header if name in group]
        if len(given) != 1:
            what = "no" if not given else f"{len(given)} ({', '.join(given)})"
            raise ModelError(f"{what} {' or '.join(group)} column; give one time column and "
                             f"one acceleration column: {_DESCRIBE}", file=str(path))
    time_name = next(name for name in table.header if name in _TIME)
    acc_name = next(name for name in table.header if name in _ACCELERATION)
    times = table.numbers(time_name) * _TIME[time_name]
    acceleration = table.numbers(acc_name) * _ACCELERATION[acc_name]
    if len(times) < 2:
        raise ModelError(f"the record has {len(times)} row of values; give at least 2",
                         file=str(path))
    steps = np.diff(times)
    if not np.all(steps > 0):
        k = int(np.argmax(~(steps > 0))) + 1
        before, here = table.text(time_name)[k - 1], table.text(time_name)[k]
        raise ModelError(f"line {table.lines[k]}, column {time_name}: time {here} is not after "
                         f"the previous row's {before} (line {table.lines[k - 1]}); the times "
                         "must increase strictly", file=str(path))
    return Record(times_s=times, acceleration=acceleration, source=str(path))
