"""Parametrised model files: a ``[parameters]`` table and numbers written as expressions.

A model file may have a ``[parameters]`` table of named numbers; any number
elsewhere in the file may then be a string expression over them (see
:mod:`vibiso.io.expressions` for the grammar)::

    [parameters]
    beta = 30.0
    k = 1e6

    [[isolators]]
    stiffness = ["k", "k", "k * 0.25", 0, 0, 0]
    orientation = { rotations_deg = [["x", "-beta"]] }

Which strings are expressions follows from the schema (:mod:`vibiso.io.schema`):
a string where the schema has a number (a ``float`` key, an element of a numeric
array such as ``point_a``, ``stiffness`` or ``inertia``, the angle of a
``rotations_deg`` step, an amplitude in a load table) is an expression; names,
labels, file names, ``kind``, ``type``, the axis of a ``rotations_deg`` step and
the foundation's point names stay strings.  A file without a ``[parameters]``
table is read exactly as before (a number written as a string is an error).
Parameters are plain numbers: they do not refer to each other, so each one is an
independent design variable and an override never conflicts with a formula.

The object a design study works with (the contract)::

    class ParametrisedModel:                 # frozen
        parameters: dict[str, float]         # the file's [parameters] values, in file order
        file: str | None
        sites: tuple[ExpressionSite, ...]    # every expression, with where it is
        data: Mapping                        # the model as read, expressions and all
        @classmethod
        def read(cls, source) -> ParametrisedModel    # parse + validate once
        def values(self, values=None) -> dict[str, float]  # all parameters, overrides checked
        def system(self, values=None) -> System        # overrides; no re-reading of the TOML
        def filled(self, values=None) -> dict          # the model dict, numbers filled in
        def write(self, path, values=None, *, keep_expressions=False) -> Path
        def tangent(self, parameters, values=None) -> (System, SystemTangent)

``values`` maps some parameter names to numbers (the others keep the file's
values); an unknown name or a value that is not a finite number is a
:class:`~vibiso.errors.ModelError`.  :meth:`ParametrisedModel.tangent` is what
:func:`vibiso.sensitivities` differentiates through.

:func:`load` (``vibiso.load``) is ``ParametrisedModel.read(source).system(parameters)``
(without building the file's own values first).
A written file loads back to the same :class:`~vibiso.model.system.System`, to
the last bit.  By default it has every expression replaced by its number and no
``[parameters]`` table (a table that no longer drives anything would mislead
whoever edits the file); a comment at its top records the source and the
values.  With ``keep_expressions=True`` it is the parametrised file itself with
the new values in its ``[parameters]`` table.  Relative file names (frequency
tables, foundation files) are rewritten to resolve from the new location.
"""

from __future__ import annotations

import math
import os
import types
import typing
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import BaseModel, Discriminator

from ..errors import ModelError, did_you_mean
from .expressions import FUNCTIONS, Expression, parse_expression
from .model_file import load_dict, read_model_file
from .schema import (
    CsvFoundationEntry,
    FrequencyTableEntry,
    ModelFile,
    OrientationEntry,
    PlateFoundationEntry,
    SpringsFoundationEntry,
    UffFoundationEntry,
)
from .schema_errors import branches

if TYPE_CHECKING:
    from ..engine.tangent import SystemTangent
    from ..model.system import System

__all__ = ["ParametrisedModel", "ExpressionSite", "load"]

#: Where the schema's numeric arrays hold strings that are not numbers: the axis of a
#: rotations_deg step (``["x", 30.0]``: only the angle may be an expression) and the
#: foundation's point names.
_ROTATION_STEPS = (OrientationEntry, "rotations_deg")
_NAMES = ((SpringsFoundationEntry, "points"), (PlateFoundationEntry, "points"))
#: The keys that name a file, relative to the model file.
_FILES = ((FrequencyTableEntry, "file"), (CsvFoundationEntry, "file"),
          (UffFoundationEntry, "file"))


def load(source: str | PathLike[str] | Mapping[str, Any],
         parameters: Mapping[str, float] | None = None) -> System:
    """Build a :class:`~vibiso.model.system.System` from a TOML model file or a dict.

    Parameters
    ----------
    source : path or mapping
        A path to a ``.toml`` model file, or the same content as a dict.
    parameters : mapping of str to float, optional
        Values that replace those of the file's ``[parameters]`` table.

    Returns
    -------
    System

    Raises
    ------
    ModelError
        Naming the file, element and key of the first mistake; for an unknown
        parameter, its name and the file's parameters.
    """
    return ParametrisedModel._parse(source).system(parameters)


@dataclass(frozen=True)
class ExpressionSite:
    """One expression in a model file, with where it is.

    Attributes
    ----------
    path : tuple of str and int
        Its place in the model dict, e.g. ``("isolators", 3, "stiffness", 2)``.
    expression : Expression
    element : str or None
    key : str
        The element and key as errors name them: ``isolators[3] "I4"``, ``stiffness[2]``.
    """

    path: tuple[str | int, ...]
    expression: Expression
    element: str | None
    key: str


@dataclass(frozen=True)
class ParametrisedModel:
    """A model file whose numbers may be expressions of its ``[parameters]``.

    Build one with :meth:`read`; :meth:`system` gives the model for any values
    of the parameters without reading the file again.

    Attributes
    ----------
    parameters : dict of str to float
        The file's ``[parameters]`` values, in file order.
    file : str or None
        The file it was read from; None for a dict.
    sites : tuple of ExpressionSite
        Every expression in the file, in file order.
    data : mapping
        The model as read, with its expressions.
    """

    parameters: dict[str, float]
    file: str | None
    sites: tuple[ExpressionSite, ...]
    data: Mapping[str, Any]

    @classmethod
    def read(cls, source: str | PathLike[str] | Mapping[str, Any]) -> ParametrisedModel:
        """Read and check a model file or dict: a bad file fails here.

        Parameters
        ----------
        source : path or mapping
            As for :func:`vibiso.load`.

        Raises
        ------
        ModelError
            Naming the file, element and key of the first mistake.
        """
        model = cls._parse(source)
        model.system()  # a file that cannot be built fails here, not at its first use
        return model

    @classmethod
    def _parse(cls, source: str | PathLike[str] | Mapping[str, Any]) -> ParametrisedModel:
        """The file read and its expressions parsed, not yet built."""
        data, file = read_model_file(source)
        if isinstance(source, Mapping):
            try:  # the model's own copy: the caller's dict may change after
                data = _copy(data)
            except RecursionError:
                pass  # a list that contains itself: load_dict says so
        if not isinstance(data, Mapping) or "parameters" not in data:
            # No [parameters]: the file as it always was, a number written as a string refused.
            return cls(parameters={}, file=file, sites=(), data=data)
        parameters = _parameters(data["parameters"], file)
        sites = []
        for path, text in _strings(data):
            element, key = _location(path, data)
            try:
                expression = parse_expression(text, parameters)
            except ModelError as err:
                raise ModelError(err.message, file=file, element=element, key=key) from None
            sites.append(ExpressionSite(path=path, expression=expression, element=element, key=key))
        return cls(parameters=parameters, file=file, sites=tuple(sites), data=data)

    def values(self, values: Mapping[str, float] | None = None) -> dict[str, float]:
        """The file's parameters with ``values`` in place of some (each checked)."""
        merged = dict(self.parameters)
        for name, value in (values or {}).items():
            if name not in self.parameters:
                known = ", ".join(self.parameters) or "none"
                raise ModelError(f'unknown parameter "{name}"{did_you_mean(str(name), merged)}'
                                 f"; the file's parameters are: {known}", file=self.file,
                                 key="parameters")
            merged[name] = _number(value, self.file, name)
        return merged

    def numbers(self, values: Mapping[str, float] | None = None) -> tuple[float, ...]:
        """The value of each expression (in the order of :attr:`sites`)."""
        merged = self.values(values)
        result = []
        for site in self.sites:
            try:
                result.append(site.expression.value(merged))
            except ModelError as err:
                raise ModelError(err.message, file=self.file, element=site.element,
                                 key=site.key) from None
        return tuple(result)

    def filled(self, values: Mapping[str, float] | None = None) -> dict[str, Any]:
        """The model dict with every expression replaced by its number, without ``[parameters]``.

        File names in it are relative to :attr:`file` (as in the source).
        """
        numbers = self.numbers(values)
        if not self.sites and "parameters" not in self.data:
            return _copy(self.data)
        result = _copy({key: value for key, value in self.data.items() if key != "parameters"})
        for site, number in zip(self.sites, numbers):
            _set(result, site.path, number)
        return result

    def system(self, values: Mapping[str, float] | None = None) -> System:
        """The model for these values of the parameters (the file's for the others).

        Raises
        ------
        ModelError
            For an unknown parameter, or an expression that cannot be evaluated
            (division by zero, a result that is not finite), naming its element and key.
        """
        if not self.sites and "parameters" not in self.data:
            self.values(values)  # an override of a file without parameters is refused
            return load_dict(self.data, file=self.file)
        return load_dict(self.filled(values), file=self.file)

    def tangent(self, parameters: Sequence[str], values: Mapping[str, float] | None = None
                ) -> tuple[System, SystemTangent]:
        """The system at ``values`` and its derivatives with respect to ``parameters``
        (:func:`vibiso.io.tangent.system_tangent`; :func:`vibiso.sensitivities` uses it)."""
        from .tangent import system_tangent

        return system_tangent(self, parameters, values)

    def write(self, path: str | PathLike[str], values: Mapping[str, float] | None = None, *,
              keep_expressions: bool = False) -> Path:
        """Write the model for ``values`` as a TOML model file.

        Parameters
        ----------
        path : path
            The file to write.
        values : mapping of str to float, optional
            Overrides of the parameters.
        keep_expressions : bool, optional
            Keep the expressions and write the values into ``[parameters]``
            instead of filling in the numbers.

        Returns
        -------
        Path
            ``path``; ``vibiso.load(path)`` gives ``self.system(values)``.
        """
        import tomli_w

        target = Path(path)
        merged = self.values(values)
        if keep_expressions:
            data = _copy(self.data)
            data["parameters"] = merged
        else:
            data = self.filled(values)
        source = Path(self.file).parent if self.file is not None else Path.cwd()
        for keys in _file_keys(data):
            name = _get(data, keys)
            _set(data, keys, _relocated(name, source, target.parent))
        source_name = " ".join((self.file or "a model dict").splitlines())
        header = [f"# Written by vibiso from {source_name}"]
        if merged:
            header.append("# with parameters: " + ", ".join(f"{k} = {v!r}"
                                                            for k, v in merged.items()))
        text = "\n".join(header) + "\n\n" + tomli_w.dumps(_plain_numbers(data))
        target.write_text(text, encoding="utf-8")
        return target


#: The lists of named tables: an expression in one is located as ``isolators[3] "I4"``.
_NAMED = ("bodies", "isolators", "load_cases", "forcing")


def _location(path: tuple[str | int, ...], data: Mapping[str, Any]) -> tuple[str | None, str]:
    """``(element, key)`` of a path into the model, as the model file's errors name them."""
    element = None
    if len(path) >= 2 and path[0] in _NAMED and isinstance(path[1], int):
        name = data[path[0]][path[1]].get("name")
        element = f"{path[0]}[{path[1]}]" + (f' "{name}"' if isinstance(name, str) else "")
        path = path[2:]
    key = "".join(f"[{part}]" if isinstance(part, int) else f".{part}" for part in path)
    return element, key.lstrip(".")


def _parameters(table: Any, file: str | None) -> dict[str, float]:
    """The ``[parameters]`` table checked: identifiers naming finite numbers."""
    if not isinstance(table, Mapping):
        raise ModelError(f"expected a table of name = number, got {table!r}", file=file,
                         key="parameters")
    result = {}
    for name, value in table.items():
        if not isinstance(name, str) or not name.isidentifier() or name in FUNCTIONS:
            raise ModelError(f"{name!r} cannot be a parameter's name; a name is letters, digits "
                             "and _, not starting with a digit, and not one of the functions "
                             f"{', '.join(FUNCTIONS)}", file=file, key=f"parameters.{name}")
        if isinstance(value, str):
            raise ModelError(f"expected a number, got {value!r}; a parameter is a number (the "
                             "parameters do not refer to each other: write the expression "
                             "where the value is used)", file=file, key=f"parameters.{name}")
        result[name] = _number(value, file, name)
    return result


def _number(value: Any, file: str | None, name: str) -> float:
    if isinstance(value, bool) or (not isinstance(value, (int, float)) and not hasattr(
            value, "__float__")):
        raise ModelError(f"expected a number, got {value!r}", file=file,
                         key=f"parameters.{name}")
    try:
        number = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ModelError(f"expected a finite number, got {value!r}", file=file,
                         key=f"parameters.{name}") from None
    if not math.isfinite(number):
        raise ModelError(f"expected a finite number, got {value!r}", file=file,
                         key=f"parameters.{name}")
    return number


def _strings(data: Mapping[str, Any]) -> list[tuple[tuple[str | int, ...], str]]:
    """Every string where the schema has a number, with its path."""
    found: list[tuple[tuple[str | int, ...], str]] = []

    def walk(value: Any, annotation: Any, path: tuple[str | int, ...]) -> None:
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            if not isinstance(value, Mapping):
                return
            for key, item in value.items():
                field = annotation.model_fields.get(key) if isinstance(key, str) else None
                if field is None or (annotation, key) in (*_NAMES, *_FILES):
                    continue
                if annotation is ModelFile and key == "parameters":
                    continue
                if (annotation, key) == _ROTATION_STEPS:
                    for n, step in enumerate(item if isinstance(item, (list, tuple)) else ()):
                        if isinstance(step, (list, tuple)) and len(step) == 2:
                            walk(step[1], float, (*path, key, n, 1))
                    continue
                walk(item, field.annotation, (*path, key))
            return
        origin = typing.get_origin(annotation)
        if origin is typing.Annotated:  # a tagged union: the branch the value's tag picks
            inner, *meta = typing.get_args(annotation)
            tags = [m.discriminator(value) for m in meta
                    if isinstance(m, Discriminator) and callable(m.discriminator)]
            if tags:
                inner = next((cls for tag, cls in branches(inner) if tag == tags[0]), None)
            if inner is not None:
                walk(value, inner, path)
            return
        if origin in (typing.Union, types.UnionType):
            for arg in typing.get_args(annotation):
                if _fits(value, arg):
                    walk(value, arg, path)
                    return
            return
        if annotation is float or annotation is Any:
            if isinstance(value, str):
                found.append((path, value))
            elif annotation is Any and isinstance(value, (list, tuple)):
                for n, item in enumerate(value):
                    walk(item, Any, (*path, n))
            return
        if origin is list and isinstance(value, (list, tuple)):
            (inner,) = typing.get_args(annotation)
            for n, item in enumerate(value):
                walk(item, inner, (*path, n))
        elif origin is dict and isinstance(value, Mapping):
            inner = typing.get_args(annotation)[1]
            for key, item in value.items():
                walk(item, inner, (*path, key))

    walk(data, ModelFile, ())
    return found


def _fits(value: Any, annotation: Any) -> bool:
    """Whether ``value`` has the shape of one branch of a union (for the walk only)."""
    if typing.get_origin(annotation) is typing.Annotated:
        return isinstance(value, Mapping)  # a tagged union of tables
    origin = typing.get_origin(annotation) or annotation
    if isinstance(origin, type) and issubclass(origin, BaseModel):
        return isinstance(value, Mapping)
    if origin is dict:
        return isinstance(value, Mapping)
    if origin is list:
        return isinstance(value, (list, tuple))
    if annotation is float:
        return isinstance(value, str)
    return False


def _file_keys(data: Mapping[str, Any]) -> tuple[tuple[str | int, ...], ...]:
    """The paths of the file names in the model (frequency tables, the foundation's file)."""
    keys: list[tuple[str | int, ...]] = []
    for n, entry in enumerate(_list(data.get("isolators"))):
        for table in ("frequency_table", "lower_frequency_table"):
            if isinstance(entry, Mapping) and isinstance(entry.get(table), Mapping) and \
                    isinstance(entry[table].get("file"), str):
                keys.append(("isolators", n, table, "file"))
    foundation = data.get("foundation")
    if isinstance(foundation, Mapping) and isinstance(foundation.get("file"), str):
        keys.append(("foundation", "file"))
    return tuple(keys)


def _list(value: Any) -> list[Any]:
    return list(value) if isinstance(value, (list, tuple)) else []


def _relocated(name: str, source: Path, target: Path) -> str:
    """``name`` (relative to ``source``) as it is seen from ``target``."""
    if Path(name).is_absolute():
        return name
    full = (source / name).resolve()
    try:
        return Path(os.path.relpath(full, target.resolve())).as_posix()
    except ValueError:  # another drive on Windows
        return str(full)


def _copy(value: Any) -> Any:
    """A copy of the dicts, lists (tuples become lists) and arrays; the numbers are shared."""
    if isinstance(value, Mapping):
        return {key: _copy(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_copy(item) for item in value]
    if isinstance(value, np.ndarray):
        return value.copy()
    return value


def _get(data: Any, path: tuple[str | int, ...]) -> Any:
    for part in path:
        data = data[part]
    return data


def _set(data: Any, path: tuple[str | int, ...], value: Any) -> None:
    _get(data, path[:-1])[path[-1]] = value


def _plain_numbers(value: Any) -> Any:
    """numpy arrays and scalars (from a dict model) as lists and Python numbers, for TOML."""
    if isinstance(value, Mapping):
        return {key: _plain_numbers(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain_numbers(item) for item in value]
    if hasattr(value, "tolist"):
        return _plain_numbers(value.tolist())
    return value
