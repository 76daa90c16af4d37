"""The one place where user values become validated float arrays.

Each helper names the key it is checking, so the :class:`ModelError` it
raises says what was expected and what came.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from numbers import Real

import numpy as np
from numpy.typing import NDArray

from ..errors import ModelError

#: The largest magnitude vibiso takes for any number in a model, and for any quantity
#: it derives from them (the mass matrix, an isolator's stiffness carried to a CoG, a
#: weight).  It is far beyond physics, and small enough that the products the
#: analyses form of two such quantities stay finite in double precision.
LARGEST = 1e100


#: Within :func:`checked_once`: (check, id(value)) -> (value, its checked result).
_CHECKED: ContextVar[dict[tuple[object, int], tuple[object, NDArray[np.float64]]] | None] = \
    ContextVar("vibiso_checked", default=None)


@contextmanager
def checked_once() -> Iterator[None]:
    """Within it, a value given again to the same check is not checked again.

    Building a model hands the same objects to several checks: a two-stage
    isolator's axes go to the isolator and to both of its springs, its
    stiffness and damping to both springs.  In this context :func:`as_vector`,
    :func:`as_six_by_six`, :func:`as_inertia` and :func:`as_axes` remember
    what they returned for each object (the object itself, not an equal one)
    and give it again: the same array where they returned the value itself, a
    copy where they made a new one, so that no two results share memory that
    did not before.  Only what passed is remembered; a value that failed is
    checked, and fails, each time.  The context holds for the build it
    encloses (nested, the outermost one), during which nothing changes the
    values it is given.
    """
    if _CHECKED.get() is not None:
        yield
        return
    token = _CHECKED.set({})
    try:
        yield
    finally:
        _CHECKED.reset(token)


def _once(check: object, value: object,
          compute: Callable[[], NDArray[np.float64]]) -> NDArray[np.float64]:
    """``compute()``, or within :func:`checked_once` what it gave for this ``value`` before."""
    memo = _CHECKED.get()
    if memo is None:
        return compute()
    known = memo.get((check, id(value)))
    if known is not None and known[0] is value:
        result = known[1]
        return result if result is value else result.copy()
    result = compute()
    memo[(check, id(value))] = (value, result)  # keeps value alive: its id stays its own
    return result


def _describe(value: object) -> str:
    arr = np.asarray(value, dtype=object)
    if arr.ndim == 0:
        return f"a scalar ({value!r})"
    if arr.ndim == 1:
        return f"{arr.shape[0]} values"
    return "an array of shape " + "x".join(str(n) for n in arr.shape)


def _non_numbers(value: object) -> list[object]:
    """The entries of a (nested) array that are not real numbers.

    Booleans and strings are not numbers here, although numpy would turn
    ``True`` into 1.0 and ``"1e6"`` into 1e6: a model file that has them is
    wrong, and saying so beats computing with a guess.
    """
    if isinstance(value, np.ndarray) and value.dtype.kind in "iuf":
        return []
    if isinstance(value, (list, tuple, np.ndarray)):
        return [bad for item in value for bad in _non_numbers(item)]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, Real):
        return [value]
    return []


#: The types a model file's numbers come as (bool, a subclass of int, is not one).
_PLAIN = frozenset({float, int})


def _plain_numbers(value: object) -> bool:
    """True when ``value`` is certainly numbers: a float or int, or a list or tuple of
    them, or of lists or tuples of them.  False means "look closer" (not "wrong")."""
    kind = type(value)
    if kind in _PLAIN:
        return True
    if kind is not list and kind is not tuple:
        return False
    for item in value:  # type: ignore[attr-defined]
        kind = type(item)
        if kind in _PLAIN:
            continue
        if kind is not list and kind is not tuple:
            return False
        for number in item:
            if type(number) not in _PLAIN:
                return False
    return True


def as_float_array(value: object, key: str) -> NDArray[np.float64]:
    """Any numeric array, checked for numbers, rectangular shape and finiteness."""
    if not (isinstance(value, np.ndarray) and value.dtype.kind in "iuf") \
            and not _plain_numbers(value):
        bad = _non_numbers(value)
        if bad:
            kind = {bool: "a boolean", str: "a string"}.get(type(bad[0]), type(bad[0]).__name__)
            where = "" if bad[0] is value else f" in {value!r}"
            raise ModelError(f"expected numbers, got {kind} ({bad[0]!r}){where}", key=key)
    try:
        arr = np.asarray(value, dtype=float)
    except ValueError:
        raise ModelError(f"expected rows of equal length, got {value!r}", key=key) from None
    # One reduction for the common case: the largest magnitude is nan or inf when a
    # value is not finite, and only then are the two checks made one by one.
    if arr.size and not np.abs(arr).max() <= LARGEST:
        if not np.all(np.isfinite(arr)):
            raise ModelError(f"values must be finite, got {value!r}", key=key)
        raise ModelError(f"{arr.flat[np.abs(arr).argmax()]:g} is too large: " + LIMIT_NOTE,
                         key=key)
    return arr


#: What the message says about :data:`LARGEST`.
LIMIT_NOTE = (f"numbers, and the quantities vibiso derives from them, must stay below "
              f"{LARGEST:g} in magnitude, so that every product it forms is finite")


def check_magnitude(value: float, what: str, key: str) -> None:
    """Refuse a derived quantity ``what`` (a phrase for the message) beyond :data:`LARGEST`."""
    if not abs(value) <= LARGEST:  # also catches an overflow to inf or a nan
        raise ModelError(f"{what} reaches {value:g}, too large: {LIMIT_NOTE}", key=key)


def _symmetric(arr: NDArray[np.float64], atol: float) -> bool:
    """``np.allclose(arr, arr.T, rtol=0, atol=atol)`` for a finite square ``arr``."""
    return bool(np.abs(arr - arr.T).max() <= atol)


_EYE3 = np.eye(3)


def as_scalar(value: object, key: str, *, minimum: float | None = None,
              strict: bool = False) -> float:
    """A finite float, optionally ``>= minimum`` (``> minimum`` if strict)."""
    if type(value) in _PLAIN and -LARGEST <= value <= LARGEST:  # type: ignore[operator]
        out = float(value)  # type: ignore[arg-type]
    else:
        arr = as_float_array(value, key)
        if arr.ndim != 0:
            raise ModelError(f"expected one number, got {_describe(value)}", key=key)
        out = float(arr)
    if minimum is not None:
        if strict and not out > minimum:
            raise ModelError(f"must be > {minimum:g}, got {out:g}", key=key)
        if not strict and not out >= minimum:
            raise ModelError(f"must be >= {minimum:g}, got {out:g}", key=key)
    return out


def as_vector(value: object, key: str, length: int = 3) -> NDArray[np.float64]:
    """A finite vector of the given length."""
    return _once(("vector", length), value, lambda: _as_vector(value, key, length))


def _as_vector(value: object, key: str, length: int) -> NDArray[np.float64]:
    arr = as_float_array(value, key)
    if arr.shape != (length,):
        raise ModelError(f"expected {length} values, got {_describe(value)}", key=key)
    return arr


def as_six_by_six(value: object, key: str, what: str) -> NDArray[np.float64]:
    """6 non-negative diagonal values or a symmetric positive semi-definite 6x6.

    ``what`` names the quantity in the message ("stiffness", "damping").
    """
    return _once("six_by_six", value, lambda: _as_six_by_six(value, key, what))


def _as_six_by_six(value: object, key: str, what: str) -> NDArray[np.float64]:
    arr = as_float_array(value, key)
    if arr.shape == (6,):
        if arr.min() < 0:
            bad = ", ".join(f"{v:g}" for v in arr[arr < 0])
            raise ModelError(f"{what} must be >= 0 along every axis, got {bad}", key=key)
        return np.diag(arr)
    if arr.shape == (6, 6):
        scale = max(np.abs(arr).max(), 1.0)
        if not _symmetric(arr, 1e-12 * scale):
            raise ModelError(f"a 6x6 {what} matrix must be symmetric", key=key)
        sym = 0.5 * (arr + arr.T)
        lowest = np.linalg.eigvalsh(sym).min()
        if lowest < -1e-12 * scale:
            raise ModelError(
                f"a 6x6 {what} matrix must be positive semi-definite "
                f"(its lowest eigenvalue is {lowest:g})", key=key)
        return sym
    raise ModelError(f"expected 6 values or a 6x6 matrix, got {_describe(value)}", key=key)


def as_inertia(value: object, key: str = "inertia") -> NDArray[np.float64]:
    """An inertia tensor from [Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or 3x3.

    The six-value form takes products of inertia ``Ixy = integral of x*y dm``,
    so the tensor holds ``-Ixy``.  The tensor must be symmetric positive
    definite and its principal moments must satisfy the triangle inequality
    (no moment exceeds the sum of the other two), as every real body does.
    """
    return _once("inertia", value, lambda: _as_inertia(value, key))


def _as_inertia(value: object, key: str) -> NDArray[np.float64]:
    arr = as_float_array(value, key)
    if arr.shape == (3,):
        tensor = np.diag(arr)
    elif arr.shape == (6,):
        ixx, iyy, izz, ixy, iyz, ixz = arr
        tensor = np.array([[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]])
    elif arr.shape == (3, 3):
        scale = max(np.abs(arr).max(), 1e-300)
        if not _symmetric(arr, 1e-12 * scale):
            raise ModelError("a 3x3 inertia tensor must be symmetric", key=key)
        tensor = 0.5 * (arr + arr.T)
    else:
        raise ModelError(
            "expected [Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or a 3x3 tensor, "
            f"got {_describe(value)}", key=key)
    principal = np.linalg.eigvalsh(tensor)
    if principal.min() <= 0:
        raise ModelError(
            "the inertia tensor must be positive definite "
            f"(principal moments {', '.join(f'{p:g}' for p in principal)})", key=key)
    slack = 1e-9 * principal.sum()
    if principal[2] > principal[0] + principal[1] + slack:
        raise ModelError(
            "principal moments violate the triangle inequality "
            f"({principal[2]:g} > {principal[0]:g} + {principal[1]:g}): no rigid body "
            "has them (Ixx + Iyy >= Izz and its permutations)", key=key)
    return tensor


def as_axes(value: object, key: str) -> NDArray[np.float64]:
    """A 3x3 orthonormal right-handed matrix (columns p, q, r)."""
    return _once("axes", value, lambda: _as_axes(value, key))


def _as_axes(value: object, key: str) -> NDArray[np.float64]:
    arr = as_float_array(value, key)
    if arr.shape != (3, 3):
        raise ModelError(f"expected a 3x3 matrix, got {_describe(value)}", key=key)
    if not np.abs(arr.T @ arr - _EYE3).max() <= 1e-6:
        raise ModelError(
            "the axes matrix must be orthonormal (columns p, q, r of unit length "
            "and mutually perpendicular)", key=key)
    (a, b, c), (d, e, f), (g, h, i) = arr.tolist()
    # The determinant, +1 or -1 to within 1e-5 here, its sign all that is asked.
    if a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g) < 0:
        raise ModelError("the axes must be right-handed (p x q = r); these are left-handed",
                         key=key)
    return arr
