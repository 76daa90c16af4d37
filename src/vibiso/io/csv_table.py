"""The one CSV reader: a header row of known column names, then rows of values.

Every CSV file vibiso reads (frequency tables, foundation FRFs) has that
shape, and every way it can go wrong gets one message naming the file, the
line and the column, what was wrong and what is allowed:

* the file must be UTF-8 text; a byte-order mark (as Notepad and Excel's
  "CSV UTF-8" write it) is accepted, anything else (Latin-1, UTF-16, binary)
  is refused;
* the header names only known columns, each once, and every required one;
* every row has one value per column; blank lines are skipped;
* numeric columns hold finite numbers.
"""

from __future__ import annotations

import codecs
import csv
import io
from collections.abc import Collection
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..errors import ModelError, did_you_mean

__all__ = ["CsvTable", "read_csv_table", "read_text"]


def read_text(path: str | Path, what: str = "file") -> str:
    """The text of a UTF-8 file (a byte-order mark is dropped), or a ModelError.

    Parameters
    ----------
    path : path
    what : str
        What the file is, for messages (``"CSV file"``, ``"model file"``).
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as err:
        raise ModelError(f"cannot read the {what}: {err.strerror or err}",
                         file=str(path)) from None
    for bom, name in ((codecs.BOM_UTF16_LE, "UTF-16"), (codecs.BOM_UTF16_BE, "UTF-16"),
                      (codecs.BOM_UTF32_LE, "UTF-32"), (codecs.BOM_UTF32_BE, "UTF-32")):
        if raw.startswith(bom) and not raw.startswith(codecs.BOM_UTF8):
            raise ModelError(f"the {what} is {name} text; it must be UTF-8 text (save it as "
                             "UTF-8, e.g. Excel's \"CSV UTF-8\")", file=str(path))
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = raw[:err.start].count(b"\n") + 1
        raise ModelError(f"line {line}: byte 0x{raw[err.start]:02x} is not UTF-8; the {what} "
                         "must be UTF-8 text (a Latin-1 or other encoding, or a binary file, "
                         "is not read)", file=str(path)) from None
    if "\x00" in text:
        line = text[:text.index("\x00")].count("\n") + 1
        raise ModelError(f"line {line}: a NUL character: this is a binary file; the {what} "
                         "must be UTF-8 text", file=str(path))
    return text


@dataclass(frozen=True, eq=False)
class CsvTable:
    """The checked content of a CSV file.

    Attributes
    ----------
    path : str
    header : tuple of str
        The column names, stripped, in the file's order.
    rows : tuple of tuple of str
        The values of each data row, stripped, one per column.
    lines : tuple of int
        The file's line number of each row, for messages.
    """

    path: str
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    lines: tuple[int, ...]

    def __contains__(self, name: str) -> bool:
        return name in self.header

    def text(self, name: str) -> tuple[str, ...]:
        """The values of one column as text."""
        k = self.header.index(name)
        return tuple(row[k] for row in self.rows)

    def numbers(self, name: str) -> NDArray[np.float64]:
        """``(nrows,)`` the values of one column as finite floats."""
        k = self.header.index(name)
        out = np.empty(len(self.rows))
        for n, (row, line) in enumerate(zip(self.rows, self.lines)):
            try:
                out[n] = float(row[k])
            except ValueError:
                raise ModelError(f'line {line}, column {name}: "{row[k]}" is not a number',
                                 file=self.path) from None
            if not np.isfinite(out[n]):
                raise ModelError(f'line {line}, column {name}: "{row[k]}" is not a finite '
                                 "number", file=self.path)
        return out


def read_csv_table(path: str | Path, columns: Collection[str], *,
                   required: Collection[str] = (), describe: str = "") -> CsvTable:
    """Read a CSV file with a header row of known columns.

    Parameters
    ----------
    path : path
    columns : collection of str
        The column names allowed.
    required : collection of str
        The columns that must be there.
    describe : str
        The columns in words, for the message about an unknown one
        (default: the list of ``columns``).

    Returns
    -------
    CsvTable

    Raises
    ------
    ModelError
        Naming the file (``file``), the line and the column.
    """
    path = Path(path)
    text = read_text(path, "CSV file")
    allowed = describe or ", ".join(columns)
    records: list[tuple[int, list[str]]] = []
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        for row in reader:
            if row and any(cell.strip() for cell in row):
                records.append((reader.line_num, [cell.strip() for cell in row]))
    except csv.Error as err:
        raise ModelError(f"line {reader.line_num}: not valid CSV ({err})",
                         file=str(path)) from None
    if len(records) < 2:
        raise ModelError(f"expected a header row ({allowed}) and at least one row of values",
                         file=str(path))
    (_, header), body = records[0], records[1:]
    seen: set[str] = set()
    for name in header:
        if not name:
            raise ModelError(f"line {records[0][0]}: an empty column name in the header; "
                             f"columns are {allowed}", file=str(path))
        if name not in columns and set(required) == set(columns):
            raise ModelError(f'the columns must be {allowed} ("{name}"'
                             f"{did_you_mean(name, columns)} is not one of them)",
                             file=str(path))
        if name not in columns:
            raise ModelError(f'unknown column "{name}"{did_you_mean(name, columns)}; columns '
                             f"are {allowed}", file=str(path))
        if name in seen:
            raise ModelError(f'the column "{name}" is given twice; each column once',
                             file=str(path))
        seen.add(name)
    missing = [name for name in required if name not in seen]
    if missing:
        raise ModelError(f"no {', '.join(missing)} column; columns are {allowed}",
                         file=str(path))
    for line, row in body:
        if len(row) != len(header):
            raise ModelError(f"line {line}: {len(row)} values, but the header has "
                             f"{len(header)} columns ({', '.join(header)}); give one value per "
                             "column", file=str(path))
    return CsvTable(path=str(path), header=tuple(header),
                    rows=tuple(tuple(row) for _, row in body),
                    lines=tuple(line for line, _ in body))
