"""A foundation of uncoupled springs: one spring to a rigid ground per point and DOF."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...engine.elements import complex_stiffness
from ...errors import ModelError
from ...model import coerce
from ...model.foundation import Foundation
from ...model.units import angular

__all__ = ["Springs", "springs_foundation"]


@dataclass(frozen=True, eq=False)
class Springs:
    """Uncoupled springs to a rigid ground under each point.

    Parameters
    ----------
    stiffness : (3,) or (6,) or (npoints, 3) or (npoints, 6) array_like
        Along x, y, z (N/m) and about them (N m/rad), global axes; one row
        for every point or one per point; > 0.
    loss_factor : float
        >= 0: each spring is ``k (1 + i eta sign(w))``.
    npoints : int
    """

    stiffness: NDArray[np.float64]
    loss_factor: float
    npoints: int
    if TYPE_CHECKING:
        # What the constructor accepts; __post_init__ coerces to the stored types above.
        def __init__(self, stiffness: ArrayLike, loss_factor: float, npoints: int) -> None: ...

    def __post_init__(self) -> None:
        k = coerce.as_float_array(self.stiffness, "stiffness")
        if k.ndim == 1:
            k = np.tile(k, (self.npoints, 1))
        if k.shape not in ((self.npoints, 3), (self.npoints, 6)):
            raise ModelError(f"expected 3 or 6 values, or {self.npoints} rows of them (one per "
                             f"point), got shape {np.shape(self.stiffness)}", key="stiffness")
        if np.any(k <= 0):
            raise ModelError("spring stiffnesses must be > 0", key="stiffness")
        object.__setattr__(self, "stiffness", k)
        object.__setattr__(self, "loss_factor",
                           coerce.as_scalar(self.loss_factor, "loss_factor", minimum=0.0))

    @property
    def dofs(self) -> int:
        """DOFs per point: 3 or 6, from the stiffness given."""
        return self.stiffness.shape[1]

    def receptance_at(self, frequencies_hz: ArrayLike) -> NDArray[np.complex128]:
        """``(nfreq, n, n)`` diagonal: ``1 / (k (1 + i eta sign(f)))``."""
        f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
        k = np.diag(self.stiffness.ravel())
        z = complex_stiffness(k, self.loss_factor * k, np.zeros_like(k), angular(f))
        out = np.zeros_like(z)
        idx = np.arange(len(k))
        out[:, idx, idx] = 1 / z[:, idx, idx]
        return out


def springs_foundation(points: Sequence[str], stiffness: ArrayLike, loss_factor: float = 0.0,
                       *, positions: ArrayLike | None = None) -> Foundation:
    """The :class:`~vibiso.model.foundation.Foundation` of uncoupled springs under the
    points: see :class:`Springs`."""
    points = (points,) if isinstance(points, str) else tuple(points)
    model = Springs(stiffness=stiffness, loss_factor=loss_factor, npoints=len(points))
    return Foundation(points=points, dofs=model.dofs, positions=positions, model=model,
                      source="uncoupled springs")
