"""An infinite thin plate loaded normal to its plane at the points.

The point mobility of an infinite thin plate is real and independent of
frequency, ``Y = 1 / (8 sqrt(B m''))`` (Cremer, Heckl and Petersson,
*Structure-borne sound*); the transfer terms between points come from the
plate's Green's function.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.special
from numpy.typing import ArrayLike, NDArray

from ...errors import AnalysisError, ModelError
from ...model import coerce
from ...model.foundation import Foundation
from ...model.units import angular

__all__ = ["InfinitePlate", "plate_point_mobility", "plate_foundation"]


def plate_point_mobility(thickness: float, youngs_modulus: float, density: float,
                         poisson_ratio: float = 0.3) -> float:
    """The point mobility of an infinite thin plate, m/(N s): ``1 / (8 sqrt(B m''))``.

    ``B = E h^3 / (12 (1 - nu^2))`` is the bending stiffness and ``m'' = rho h``
    the mass per area; the mobility is real (a resistance) and independent of
    frequency.

    Parameters
    ----------
    thickness, youngs_modulus, density : float
        > 0: m, Pa, kg/m^3.
    poisson_ratio : float
        Between -1 and 0.5 (exclusive).
    """
    h = coerce.as_scalar(thickness, "thickness", minimum=0.0, strict=True)
    e = coerce.as_scalar(youngs_modulus, "youngs_modulus", minimum=0.0, strict=True)
    rho = coerce.as_scalar(density, "density", minimum=0.0, strict=True)
    nu = coerce.as_scalar(poisson_ratio, "poisson_ratio")
    if not -1 < nu < 0.5:
        raise ModelError(f"must be between -1 and 0.5 (exclusive), got {nu:g}",
                         key="poisson_ratio")
    bending = e * h**3 / (12 * (1 - nu**2))
    return 1 / (8 * np.sqrt(bending * rho * h))


@dataclass(frozen=True, eq=False)
class InfinitePlate:
    """An infinite thin plate, loaded normal to its plane at the points.

    The normal receptance at a point is ``Y / (i w)`` with ``Y`` from
    :func:`plate_point_mobility`; the plate is taken as rigid in its own
    plane (its in-plane receptance is negligible next to the bending one).
    Without ``positions`` the points are uncoupled, an approximation good
    when they are many bending wavelengths apart; with them the transfer
    receptance from the Green's function of the infinite plate is added::

        R(r) = Y / (i w) [H0^(2)(k r) - (2i/pi) K0(k r)],  k^4 = w^2 m'' / B

    (``e^{+i w t}``, outgoing waves), which is ``Y / (i w)`` at ``r = 0``.

    Parameters
    ----------
    thickness, youngs_modulus, density, poisson_ratio : float
        m, Pa, kg/m^3.
    normal : (3,) array_like
        The plate's normal in global axes.
    positions : (npoints, 3) array_like, optional
        The points, for the transfer terms (distances in the plate's plane).
    npoints : int
    """

    thickness: float
    youngs_modulus: float
    density: float
    poisson_ratio: float
    normal: NDArray[np.float64]
    positions: NDArray[np.float64] | None
    npoints: int
    if TYPE_CHECKING:
        # What the constructor accepts; __post_init__ coerces to the stored types above.
        def __init__(self, thickness: float, youngs_modulus: float, density: float,
                     poisson_ratio: float, normal: ArrayLike, positions: ArrayLike | None,
                     npoints: int) -> None: ...

    def __post_init__(self) -> None:
        normal = coerce.as_vector(self.normal, "normal")
        if np.linalg.norm(normal) == 0:
            raise ModelError("must not be the zero vector", key="normal")
        object.__setattr__(self, "normal", normal / np.linalg.norm(normal))
        if self.positions is not None:
            pos = coerce.as_float_array(self.positions, "positions")
            if pos.shape != (self.npoints, 3):
                raise ModelError(f"expected {self.npoints} rows of 3 coordinates, got shape "
                                 f"{pos.shape}", key="positions")
            object.__setattr__(self, "positions", pos)
        plate_point_mobility(self.thickness, self.youngs_modulus, self.density,
                             self.poisson_ratio)  # validates the material

    @property
    def dofs(self) -> int:
        """DOFs per point: the three translations (the plate does not turn at them)."""
        return 3

    @property
    def mobility(self) -> float:
        """The point mobility, m/(N s)."""
        return plate_point_mobility(self.thickness, self.youngs_modulus, self.density,
                                    self.poisson_ratio)

    def receptance_at(self, frequencies_hz: ArrayLike) -> NDArray[np.complex128]:
        """``(nfreq, 3 npoints, 3 npoints)``: ``n n^T R(r_ij)`` per pair of points."""
        w = angular(np.atleast_1d(frequencies_hz))
        if np.any(w <= 0):
            raise AnalysisError("an infinite plate has no static stiffness: its receptance at "
                                "0 Hz is infinite; use frequencies > 0 Hz")
        point = self.mobility / (1j * w)
        n = self.npoints
        if self.positions is None:
            transfer = point[:, None, None] * np.eye(n)
        else:
            rel = self.positions[:, None, :] - self.positions[None, :, :]
            rel -= (rel @ self.normal)[..., None] * self.normal
            r = np.linalg.norm(rel, axis=2)
            bending = self.youngs_modulus * self.thickness**3 / (12 * (1 - self.poisson_ratio**2))
            k = np.sqrt(w * np.sqrt(self.density * self.thickness / bending))
            kr = np.maximum(k[:, None, None] * r[None], 1e-300)
            green = scipy.special.hankel2(0, kr) - 2j / np.pi * scipy.special.k0(kr)
            transfer = point[:, None, None] * np.where(r[None] == 0, 1.0, green)
        return np.asarray(np.kron(transfer, np.outer(self.normal, self.normal)), dtype=complex)


def plate_foundation(points: Sequence[str], thickness: float, youngs_modulus: float,
                     density: float, poisson_ratio: float = 0.3, *,
                     positions: ArrayLike | None = None, normal: ArrayLike = (0, 0, 1),
                     coupled: bool = False) -> Foundation:
    """The :class:`~vibiso.model.foundation.Foundation` of an infinite thin plate under
    the points: see :class:`InfinitePlate`.

    With ``coupled`` the points' transfer receptances are included, which
    needs their ``positions``.
    """
    points = (points,) if isinstance(points, str) else tuple(points)
    if coupled and positions is None:
        raise ModelError("the coupled plate needs the points' positions", key="positions")
    model = InfinitePlate(thickness=thickness, youngs_modulus=youngs_modulus,
                          density=density, poisson_ratio=poisson_ratio, normal=normal,
                          positions=positions if coupled else None, npoints=len(points))
    return Foundation(points=points, dofs=3, positions=positions, model=model,
                      source=f"infinite plate {thickness * 1e3:g} mm")
