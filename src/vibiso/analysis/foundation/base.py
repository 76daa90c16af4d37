"""What a foundation model gives, and the :class:`Foundation` that carries one.

A foundation model (the protocol :class:`FoundationModel`) knows its DOFs
per point, its number of points and its receptance at those points' DOFs at
any frequency.  One module per model, as scikit-rf has one per medium:

* :mod:`.springs`: uncoupled springs with a loss factor;
* :mod:`.plate`: an infinite thin plate, with or without transfer terms;
* :mod:`.measured`: a table of receptance (or mobility, accelerance) against
  frequency, from arrays or the files read in :mod:`vibiso.io`.

A :class:`Foundation` adds what the coupling needs: the points' labels (and
where they are), and so the DOF labels ``"<point>.<dof>"`` of the matrix.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...errors import AnalysisError, ModelError
from ...model import coerce
from ...model.labels import DOF_NAMES
from .measured import MeasuredReceptance, to_receptance
from .plate import InfinitePlate
from .springs import Springs

__all__ = ["FoundationModel", "Foundation", "POINT_DOFS"]

#: The DOF names of one attachment point, for 3 or 6 DOFs per point.
POINT_DOFS = {3: DOF_NAMES[:3], 6: DOF_NAMES}


@runtime_checkable
class FoundationModel(Protocol):
    """A foundation model: its receptance at the points' DOFs.

    Row and column ``dofs * k + j`` of the receptance is DOF ``j`` (x, y, z
    and, with six, rx, ry, rz; global axes) of point ``k``.
    """

    @property
    def dofs(self) -> int:
        """DOFs per point, 3 or 6."""

    @property
    def npoints(self) -> int:
        """Number of points."""

    def receptance_at(self, frequencies_hz: ArrayLike) -> NDArray[np.complex128]:
        """``(nfreq, n, n)`` receptance at the frequencies (Hz), ``n = dofs * npoints``;
        an :class:`~vibiso.errors.AnalysisError` where the model has no value."""


@dataclass(frozen=True, eq=False)
class Foundation:
    """The receptance of a foundation at the isolators' ground attachment points.

    Row and column ``dofs * k + j`` of the matrix is DOF ``j`` (x, y, z and,
    with six DOFs, rx, ry, rz; global axes) of point ``k``: m/N, rad/N,
    m/(N m), rad/(N m).  A zero row and column is a rigid direction.  With
    three DOFs per point the foundation does not turn at the points: the
    isolators' moments go into it but do no work.

    Parameters
    ----------
    points : sequence of str
        One label per point.  Without ``positions`` the labels are the names
        of the grounded isolators, each isolator its own point.
    dofs : {3, 6}, optional
        DOFs per point: the model's, or 3 for a table.
    frequencies_hz : (nfreq,) array_like, optional
        Strictly increasing, >= 0: the grid of ``receptance``.
    receptance : (nfreq, n, n) array_like of complex, optional
        ``n = dofs * len(points)``: a :class:`~.measured.MeasuredReceptance`.
    positions : (npoints, 3) array_like, optional
        Where the points are: every grounded isolator is then attached to the
        point at its ``point_b`` (several isolators may share one).
    model : FoundationModel, optional
        Instead of ``frequencies_hz`` and ``receptance``.
    source : str
        Where the data came from, for messages.
    """

    points: tuple[str, ...]
    dofs: int | None = None
    frequencies_hz: NDArray[np.float64] | None = None
    receptance: NDArray[np.complex128] | None = None
    positions: NDArray[np.float64] | None = None
    model: FoundationModel | None = None
    source: str = ""

    def __post_init__(self) -> None:
        points = (self.points,) if isinstance(self.points, str) else tuple(self.points)
        if not points or not all(isinstance(p, str) and p for p in points):
            raise ModelError(f"expected a list of point labels, got {self.points!r}",
                             key="points")
        if len(set(points)) != len(points):
            raise ModelError("point labels must be unique", key="points")
        object.__setattr__(self, "points", points)
        if (self.model is None) == (self.receptance is None):
            raise ModelError("give either a receptance table (frequencies_hz, receptance) or "
                             "a foundation model", key="receptance")
        if self.model is not None and not isinstance(self.model, FoundationModel):
            raise ModelError("expected a foundation model (dofs, npoints, receptance_at), "
                             f"got {type(self.model).__name__}", key="model")
        dofs = self.dofs if self.dofs is not None else (
            3 if self.model is None else self.model.dofs)
        if dofs not in POINT_DOFS:
            raise ModelError(f"expected 3 or 6 DOFs per point, got {dofs!r}", key="dofs")
        object.__setattr__(self, "dofs", dofs)
        if self.positions is not None:
            pos = coerce.as_float_array(self.positions, "positions")
            if pos.shape != (len(points), 3):
                raise ModelError(f"expected {len(points)} rows of 3 coordinates, got shape "
                                 f"{pos.shape}", key="positions")
            object.__setattr__(self, "positions", pos)
        if self.model is not None:
            if (self.model.dofs, self.model.npoints) != (dofs, len(points)):
                raise ModelError(f"the model has {self.model.npoints} points of "
                                 f"{self.model.dofs} DOFs, the foundation {len(points)} of "
                                 f"{dofs}", key="model")
            return
        values = np.asarray(self.receptance, dtype=complex)
        freq = coerce.as_float_array(self.frequencies_hz, "frequencies_hz")
        n = dofs * len(points)
        if values.shape != (freq.size, n, n):
            raise ModelError(
                f"expected shape ({freq.size}, {n}, {n}): {freq.size} frequencies, "
                f"{len(points)} points x {dofs} DOFs, got {values.shape}", key="receptance")
        table = MeasuredReceptance(freq, values, dofs, self.source)
        object.__setattr__(self, "frequencies_hz", table.frequencies_hz)
        object.__setattr__(self, "receptance", table.receptance)

    @property
    def size(self) -> int:
        """Number of attachment DOFs, ``dofs * len(points)``."""
        return self.dofs * len(self.points)

    @property
    def dof_labels(self) -> tuple[str, ...]:
        """``"<point>.<dof>"`` in the matrix's order."""
        return tuple(f"{p}.{d}" for p in self.points for d in POINT_DOFS[self.dofs])

    @property
    def receptance_model(self) -> FoundationModel:
        """The model that gives the receptance: ``model``, or the table as a
        :class:`~.measured.MeasuredReceptance`."""
        if self.model is not None:
            return self.model
        return MeasuredReceptance(self.frequencies_hz, self.receptance, self.dofs, self.source)

    @classmethod
    def from_mobility(cls, points: Sequence[str], frequencies_hz: ArrayLike,
                      mobility: ArrayLike, *, dofs: int = 3,
                      positions: ArrayLike | None = None, source: str = "") -> Foundation:
        """A tabulated foundation from its mobility ``Y = i w R`` (m/(N s), ...).

        0 Hz is not allowed: a mobility says nothing about the static receptance.
        """
        freq = coerce.as_float_array(frequencies_hz, "frequencies_hz")
        values = np.asarray(mobility, dtype=complex)
        if values.ndim != 3 or freq.ndim != 1 or len(values) != freq.size:
            raise ModelError(f"expected ({freq.size}, n, n) values, got shape {values.shape}",
                             key="mobility")
        return cls(points=tuple(points), dofs=dofs, frequencies_hz=freq,
                   receptance=to_receptance(values, freq, "mobility", source),
                   positions=positions, source=source)

    @classmethod
    def springs(cls, points: Sequence[str], stiffness: ArrayLike, loss_factor: float = 0.0,
                *, positions: ArrayLike | None = None) -> Foundation:
        """Uncoupled springs: see :class:`~.springs.Springs`."""
        points = (points,) if isinstance(points, str) else tuple(points)
        model = Springs(stiffness=stiffness, loss_factor=loss_factor, npoints=len(points))
        return cls(points=points, dofs=model.dofs, positions=positions, model=model,
                   source="uncoupled springs")

    @classmethod
    def infinite_plate(cls, points: Sequence[str], thickness: float, youngs_modulus: float,
                       density: float, poisson_ratio: float = 0.3, *,
                       positions: ArrayLike | None = None, normal: ArrayLike = (0, 0, 1),
                       coupled: bool = False) -> Foundation:
        """An infinite thin plate: see :class:`~.plate.InfinitePlate`.

        With ``coupled`` the points' transfer receptances are included, which
        needs their ``positions``.
        """
        points = (points,) if isinstance(points, str) else tuple(points)
        if coupled and positions is None:
            raise ModelError("the coupled plate needs the points' positions", key="positions")
        model = InfinitePlate(thickness=thickness, youngs_modulus=youngs_modulus,
                              density=density, poisson_ratio=poisson_ratio, normal=normal,
                              positions=positions if coupled else None, npoints=len(points))
        return cls(points=points, dofs=3, positions=positions, model=model,
                   source=f"infinite plate {thickness * 1e3:g} mm")

    def receptance_at(self, frequencies_hz: ArrayLike) -> NDArray[np.complex128]:
        """``(nfreq, n, n)`` receptance at the given frequencies (Hz)."""
        f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
        out = np.asarray(self.receptance_model.receptance_at(f), dtype=complex)
        if out.shape != (len(f), self.size, self.size):
            raise AnalysisError(f"the foundation's model gives receptances of shape "
                                f"{out.shape}, not ({len(f)}, {self.size}, {self.size})")
        if not np.all(np.isfinite(out)):
            raise AnalysisError("the foundation's model gives receptances that are not finite")
        return out

    def dynamic_stiffness_at(self, frequencies_hz: ArrayLike) -> NDArray[np.complex128]:
        """``(nfreq, n, n)`` ``Z_f = R_f^-1``; an error where the receptance is singular."""
        r = self.receptance_at(frequencies_hz)
        try:
            return np.linalg.inv(r)
        except np.linalg.LinAlgError:
            raise AnalysisError("the foundation's receptance is singular (a rigid direction): "
                                "it has no dynamic stiffness") from None
