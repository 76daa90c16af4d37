"""Named points on the bodies: where a clearance (sway space) to the surroundings is checked."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ModelError
from . import coerce

__all__ = ["Point", "check_clearance"]


def check_clearance(value: object, key: str) -> float | NDArray[np.float64] | None:
    """A clearance: None, one distance > 0 (on the magnitude of a translation) or three
    (one per axis), m."""
    if value is None:
        return None
    arr = coerce.as_float_array(value, key)
    if arr.shape not in ((), (3,)):
        raise ModelError(f"expected one clearance (m, on the magnitude of the motion) or 3 "
                         f"(one per axis), got shape {arr.shape}", key=key)
    if not np.all(arr > 0):
        raise ModelError(f"a clearance must be > 0 m, got {value!r}", key=key)
    return float(arr) if arr.ndim == 0 else arr


@dataclass(frozen=True, eq=False)
class Point:
    """A named point fixed to a body, e.g. a pipe flange or a cable gland.

    Parameters
    ----------
    name : str
    body : str
        The body it moves with.
    position : (3,) array_like
        Global position, m.
    sway_space : float or (3,) array_like, optional
        The clearance to the surroundings, m: one value for the magnitude of
        the point's displacement relative to the foundation, or three for its
        x, y and z components.  A shock analysis flags a point that moves
        further.
    """

    name: str
    body: str
    position: NDArray[np.float64]
    sway_space: float | NDArray[np.float64] | None = None

    if TYPE_CHECKING:
        # What the constructor accepts; __post_init__ coerces to the stored types above.
        def __init__(self, name: str, body: str, position: ArrayLike,
                     sway_space: ArrayLike | None = None) -> None: ...

    def __post_init__(self) -> None:
        try:
            if not isinstance(self.name, str) or not self.name:
                raise ModelError(f"expected a non-empty name, got {self.name!r}", key="name")
            if not isinstance(self.body, str) or not self.body:
                raise ModelError(f"expected a body name, got {self.body!r}", key="body")
            object.__setattr__(self, "position", coerce.as_vector(self.position, "position"))
            object.__setattr__(self, "sway_space", check_clearance(self.sway_space,
                                                                   "sway_space"))
        except ModelError as err:
            raise err.located(element=f"point {self.name!r}") from None
