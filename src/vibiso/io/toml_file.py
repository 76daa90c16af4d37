"""The one TOML reader: every TOML file vibiso reads (model, study) goes through it.

:func:`read_toml` opens the file, decodes it (UTF-8, with or without a byte-order
mark), parses it and refuses what Python cannot read (nesting too deep for the
parser, an integer of thousands of digits), each with one message naming the
file and, where it can be found, the line.
"""

from __future__ import annotations

import re
import sys
import tomllib
from collections.abc import Callable, Mapping
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ModelError

__all__ = ["read_toml", "decode", "plain", "MAX_DEPTH"]


def read_toml(path: str | PathLike[str], what: str = "model file") -> dict[str, Any]:
    """The content of a TOML file, or a :class:`~vibiso.errors.ModelError` naming it.

    Parameters
    ----------
    path : path
    what : str
        What the file is, for messages: ``"model file"``, ``"study file"``.

    Returns
    -------
    dict

    Raises
    ------
    ModelError
        The file unreadable, not UTF-8, a TOML syntax error (with its line),
        nesting too deep to read or an integer too long to read.
    """
    if not isinstance(path, (str, PathLike)) or isinstance(path, bytes):
        raise ModelError(f"expected the path of a TOML {what} (a str or a pathlib.Path), got "
                         f"{type(path).__name__}")
    if not str(path).strip():
        raise ModelError(f'expected the path of a TOML {what}, got an empty path ("")')
    path = Path(path)
    file = str(path)
    try:
        raw = path.read_bytes()
    except OSError as err:
        raise ModelError(f"cannot read the {what}: {err.strerror}", file=file) from None
    text = decode(raw, file, what)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        message = str(err)
        # tomllib gives no line for a construct left open at the end; name the last one.
        last = len(text.rstrip().splitlines())
        message = message.replace("(at end of document)",
                                  f"(at end of document, after line {last})")
        raise ModelError(f"TOML syntax error: {message}", file=file) from None
    except RecursionError:
        raise ModelError(f"TOML: arrays or tables nested too deeply to read (line "
                         f"{_deepest_line(text)}); a {what}'s deepest value is a matrix, "
                         "a list of lists", file=file) from None
    except ValueError as err:
        # Python refuses to parse an integer of more than sys.get_int_max_str_digits() digits.
        raise ModelError(f"TOML: {_long_integer(text, err)}", file=file) from None


#: Byte-order marks of encodings that are not UTF-8, for a message that names them.
_OTHER_BOMS = ((b"\xff\xfe\x00\x00", "UTF-32"), (b"\x00\x00\xfe\xff", "UTF-32"),
               (b"\xff\xfe", "UTF-16"), (b"\xfe\xff", "UTF-16"))


def decode(raw: bytes, file: str, what: str = "model file") -> str:
    """The file's text: UTF-8, with or without the byte-order mark Notepad and Excel write."""
    if raw.startswith(b"\xef\xbb\xbf"):
        raw = raw[3:]
    for bom, name in _OTHER_BOMS:
        if raw.startswith(bom):
            raise ModelError(f"the file is {name} text; a {what} must be UTF-8 (save it "
                             'with the encoding "UTF-8")', file=file)
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as err:
        line = raw.count(b"\n", 0, err.start) + 1
        column = err.start - (raw.rfind(b"\n", 0, err.start) + 1) + 1
        raise ModelError(f"not UTF-8 text: byte 0x{raw[err.start]:02x} at line {line}, column "
                         f"{column} is not valid UTF-8 (a Latin-1 or Windows-1252 character, "
                         f"or not a text file); save the {what} as UTF-8",
                         file=file) from None


def _deepest_line(text: str) -> int:
    """The line where brackets are nested deepest."""
    depth = best = 0
    where = 1
    for number, line in enumerate(text.splitlines(), start=1):
        for char in line:
            depth += (char in "[{") - (char in "]}")
            if depth > best:
                best, where = depth, number
    return where


def _long_integer(text: str, err: ValueError) -> str:
    """The message for an integer too long to read, with its line when it can be found."""
    limit = sys.get_int_max_str_digits()
    for number, line in enumerate(text.splitlines(), start=1):
        if re.search(rf"\d{{{limit + 1},}}", line.replace("_", "")):
            key = line.split("=", 1)[0].strip() if "=" in line else None
            where = f'line {number}' + (f' (key "{key}")' if key else "")
            return (f"{where}: an integer of more than {limit} digits; a number must be "
                    "finite in double precision (below about 1.8e308)")
    return f"cannot read a value: {err}"


#: Lists nest no deeper than this in a model or study (a table of rows is 2 deep).
MAX_DEPTH = 8
#: Values that :func:`plain` passes on as they are (exact types: a subclass, such as
#: numpy's float64, is converted).  An int is not one: it is checked for its size.
_SCALARS = frozenset({float, str, bool})


def _key(loc: list[Any]) -> tuple[str | None, str | None]:
    key = "".join(f"[{part}]" if isinstance(part, int) else f".{part}" for part in loc)
    return None, key.lstrip(".") or None


def plain(data: Mapping[str, Any], file: str | None,
          locate: Callable[[list[Any]], tuple[str | None, str | None]] = _key,
          what: str = "model") -> dict[str, Any]:
    """A file's content (or the same as a dict) as plain dicts, lists, str, bool, int
    and float, checked for size.

    A Python user passes numpy arrays, tuples and numpy scalars where the file
    has arrays and numbers: they become lists and Python numbers here, so the
    schema sees what a TOML file would give.  An integer beyond the range of a
    float, and lists nested past :data:`MAX_DEPTH`, are refused with their key.

    Parameters
    ----------
    data : mapping
    file : str or None
        For messages.
    locate : callable, optional
        ``(element, key)`` of a path into ``data``, for messages; default the key path.
    what : str
        ``"model"`` or ``"study"``, for messages.
    """
    def error(message: str, loc: list[Any]) -> ModelError:
        element, key = locate(loc)
        return ModelError(message, file=file, element=element, key=key)

    def walk(value: Any, loc: list[Any], depth: int) -> Any:
        # depth: how many of loc's parts are integers (list indices), as the limit counts.
        if isinstance(value, Mapping):
            return {key: item if type(item) in _SCALARS
                    else walk(item, [*loc, key], depth + isinstance(key, int))
                    for key, item in value.items()}
        if isinstance(value, np.ndarray):
            value = value.tolist()
        if isinstance(value, (list, tuple)):
            if depth >= MAX_DEPTH:
                raise error(f"lists nested more than {MAX_DEPTH} deep; the deepest value in "
                            f"a {what} is a matrix, a list of lists", loc)
            return [item if type(item) in _SCALARS else walk(item, [*loc, n], depth + 1)
                    for n, item in enumerate(value)]
        if isinstance(value, np.generic):
            value = value.item()
        if isinstance(value, int) and not isinstance(value, bool):
            try:
                float(value)
            except OverflowError:
                raise error(f"an integer of {len(str(abs(value)))} digits is too large; a "
                            "number must be finite in double precision (below about 1.8e308)",
                            loc) from None
        return value

    if not isinstance(data, Mapping):
        raise ModelError(f"expected a table (a dict of keys), got {type(data).__name__}",
                         file=file)
    try:
        return walk(data, [], 0)
    except RecursionError:
        raise ModelError("tables nested too deeply (or a list that contains itself); the "
                         f"deepest value in a {what} is a matrix, a list of lists",
                         file=file) from None
