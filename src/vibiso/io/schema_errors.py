"""pydantic's validation errors in vibiso's terms, for every file schema in :mod:`vibiso.io`.

A file's first mistake becomes one :class:`~vibiso.errors.ModelError` message
(``unknown key (did you mean "decouple"?); allowed keys: ...``, ``missing required
key``, ``expected one of ...``); the caller adds the file, the element and the key.
The branches of a union are tagged (``Tag("springs")``): a tag in an error's
location is dropped from the key, and names the branch whose keys are allowed.
"""

from __future__ import annotations

import typing
from collections.abc import Iterable
from typing import Any

from pydantic import BaseModel, Tag, ValidationError

from ..errors import did_you_mean

__all__ = ["first_error", "message", "allowed_keys", "branches", "plain_loc"]


def first_error(err: ValidationError) -> Any:
    """The error to report: a misspelt key is both unknown and (the right one) missing,
    and the unknown key's message suggests the right one, so it goes first."""
    errors = err.errors()
    return next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])


def branches(annotation: Any) -> list[tuple[str | None, type[BaseModel]]]:
    """The schema classes an annotation holds (through unions, lists, dicts and
    ``Annotated``), each with its union tag, or None."""
    out: list[tuple[str | None, type[BaseModel]]] = []

    def walk(hint: Any, tag: str | None) -> None:
        if isinstance(hint, type) and issubclass(hint, BaseModel):
            out.append((tag, hint))
            return
        if typing.get_origin(hint) is typing.Annotated:
            inner, *meta = typing.get_args(hint)
            tags = [m.tag for m in meta if isinstance(m, Tag)]
            walk(inner, tags[0] if tags else tag)
            return
        for arg in typing.get_args(hint):
            walk(arg, tag)

    walk(annotation, None)
    return out


def _walk(loc: Iterable[Any], root: type[BaseModel]) -> tuple[type[BaseModel], list[Any]]:
    """The schema class where ``loc`` ends, and ``loc`` without union tags."""
    schema, key = root, []
    choices: list[tuple[str | None, type[BaseModel]]] = []
    for part in loc:
        if isinstance(part, str) and part in schema.model_fields and not (
                len(choices) > 1 and any(tag == part for tag, _ in choices)):
            key.append(part)
            choices = branches(schema.model_fields[part].annotation)
            if choices:
                schema = choices[0][1]
            continue
        tagged = [cls for tag, cls in choices if tag is not None and tag == part]
        if tagged:  # a union's tag: the branch, not a key
            schema, choices = tagged[0], []
            continue
        key.append(part)  # a list index or a table's own key
    return schema, key


def plain_loc(loc: Iterable[Any], root: type[BaseModel]) -> list[Any]:
    """An error's location without the union tags pydantic puts in it."""
    return _walk(loc, root)[1]


def allowed_keys(loc: Iterable[Any], root: type[BaseModel]) -> list[str]:
    """The keys allowed where ``loc`` (a key's location) points."""
    return list(_walk(list(loc)[:-1], root)[0].model_fields)


def message(error: Any, root: type[BaseModel]) -> str:
    """The message for one pydantic error, without its location."""
    kind = error["type"]
    loc = error["loc"]
    if kind == "extra_forbidden":
        allowed = allowed_keys(loc, root)
        return (f"unknown key{did_you_mean(str(loc[-1]), allowed)}; allowed keys: "
                f"{', '.join(allowed)}")
    if kind == "missing":
        return "missing required key"
    if kind in ("model_type", "dict_type", "model_attributes_type"):
        return f"expected a table (key = value pairs), got {error['input']!r}"
    if kind == "too_short":
        return f"needs at least {error['ctx']['min_length']} entry, got {len(error['input'])}"
    if kind == "literal_error":
        allowed = [part.strip(" '") for part in
                   error["ctx"]["expected"].replace(" or ", ", ").split(",")]
        got = error["input"]
        hint = did_you_mean(got, allowed) if isinstance(got, str) else ""
        return f"expected one of {', '.join(allowed)}, got {got!r}{hint}"
    if kind == "value_error":
        return str(error["ctx"]["error"])
    msg = error["msg"]
    return f"{msg[0].lower()}{msg[1:]}, got {error['input']!r}"
