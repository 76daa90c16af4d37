"""The foundation a model stands on, as a model file's ``[foundation]`` describes it.

A :class:`Foundation` is a value: the attachment points' labels (and where they are),
their DOFs, and either a table of receptance against frequency or a receptance model
(an object with ``dofs``, ``npoints`` and ``receptance_at``: the models of
:mod:`vibiso.analysis.foundation`, or a user's own).  What is computed from it, the
receptance at any frequency and its dynamic stiffness, is in
:mod:`vibiso.analysis.foundation.base`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ModelError, did_you_mean
from . import coerce
from .labels import DOF_NAMES
from .units import angular

if TYPE_CHECKING:
    from collections.abc import Sequence

    from ..analysis.foundation.base import FoundationModel

__all__ = ["Foundation", "POINT_DOFS", "FRF_KINDS", "to_receptance", "check_receptance_table"]

#: The DOF names of one attachment point, for 3 or 6 DOFs per point.
POINT_DOFS = {3: DOF_NAMES[:3], 6: DOF_NAMES}
#: Power of ``i w`` that a receptance is multiplied by to give each kind.
FRF_KINDS = {"receptance": 0, "mobility": 1, "accelerance": 2}


def to_receptance(values: ArrayLike, frequencies_hz: ArrayLike, kind: str,
                  source: str = "") -> NDArray[np.complex128]:
    """``(nfreq, n, n)`` receptance from a receptance, mobility or accelerance table.

    Parameters
    ----------
    values : (nfreq, n, n) array_like of complex
    frequencies_hz : (nfreq,) array_like
    kind : {"receptance", "mobility", "accelerance"}
        A mobility ``Y = i w R`` or accelerance ``A = -w^2 R`` needs every
        frequency > 0 Hz.
    source : str
        The file, for messages.
    """
    if kind not in FRF_KINDS:
        raise ModelError(f'unknown kind "{kind}"{did_you_mean(kind, FRF_KINDS)}; use one of '
                         f"{', '.join(FRF_KINDS)}", file=source or None, key="kind")
    freq = np.asarray(frequencies_hz, dtype=float)
    power = FRF_KINDS[kind]
    if power and np.any(freq <= 0):
        raise ModelError(f"a {kind} at 0 Hz says nothing about the receptance; "
                         "give frequencies > 0 Hz", file=source or None, key="frequencies_hz")
    return np.asarray(values, dtype=complex) / ((1j * angular(freq)) ** power)[:, None, None]


def check_receptance_table(frequencies_hz: ArrayLike, receptance: ArrayLike, dofs: int
                           ) -> tuple[NDArray[np.float64], NDArray[np.complex128]]:
    """A receptance table's frequencies (strictly increasing, >= 0 Hz) and its
    ``(nfreq, n, n)`` finite values, ``n`` a whole number of points of ``dofs`` DOFs."""
    freq = coerce.as_float_array(frequencies_hz, "frequencies_hz")
    if freq.ndim != 1 or freq.size == 0 or freq[0] < 0 or np.any(np.diff(freq) <= 0):
        raise ModelError("frequencies must be a list >= 0 Hz, strictly increasing",
                         key="frequencies_hz")
    values = np.asarray(receptance, dtype=complex)
    if values.ndim != 3 or values.shape[0] != freq.size or values.shape[1] != values.shape[2]:
        raise ModelError(f"expected shape ({freq.size}, n, n), one square matrix per "
                         f"frequency, got {values.shape}", key="receptance")
    if values.shape[1] % dofs:
        raise ModelError(f"{values.shape[1]} rows are no whole number of points of "
                         f"{dofs} DOFs", key="receptance")
    if not np.all(np.isfinite(values)):
        raise ModelError("values must be finite", key="receptance")
    return freq, values


def _is_receptance_model(model: object) -> bool:
    """Whether ``model`` has what a foundation model has (the protocol
    :class:`~vibiso.analysis.foundation.base.FoundationModel`, checked by its members)."""
    return all(hasattr(model, name) for name in ("dofs", "npoints")) \
        and callable(getattr(model, "receptance_at", None))


@dataclass(frozen=True, eq=False)
class Foundation:
    """The foundation at the isolators' ground attachment points: its points and
    either its receptance table or the receptance model that gives it.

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
        ``n = dofs * len(points)``: computed as a
        :class:`~vibiso.analysis.foundation.measured.MeasuredReceptance`.
    positions : (npoints, 3) array_like, optional
        Where the points are: every grounded isolator is then attached to the
        point at its ``point_b`` (several isolators may share one).
    model : FoundationModel, optional
        Instead of ``frequencies_hz`` and ``receptance``: a receptance model
        (:mod:`vibiso.analysis.foundation`; :func:`~vibiso.analysis.foundation.springs_foundation`
        and :func:`~vibiso.analysis.foundation.plate_foundation` build the Foundation of one).
    source : str
        Where the data came from, for messages.
    """

    points: tuple[str, ...]
    # None (the default) means the model's, or 3: __post_init__ always stores an int,
    # which the checker cannot know from the default.
    dofs: int = None  # type: ignore[assignment]
    frequencies_hz: NDArray[np.float64] | None = None
    receptance: NDArray[np.complex128] | None = None
    positions: NDArray[np.float64] | None = None
    model: FoundationModel | None = None
    source: str = ""

    if TYPE_CHECKING:
        # What the constructor accepts; __post_init__ coerces to the stored types above.
        def __init__(self, points: str | Sequence[str], dofs: int | None = None,
                     frequencies_hz: ArrayLike | None = None, receptance: ArrayLike | None = None,
                     positions: ArrayLike | None = None, model: FoundationModel | None = None,
                     source: str = "") -> None: ...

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
        if self.model is not None and not _is_receptance_model(self.model):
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
        freq, values = check_receptance_table(freq, values, dofs)
        object.__setattr__(self, "frequencies_hz", freq)
        object.__setattr__(self, "receptance", values)

    @property
    def size(self) -> int:
        """Number of attachment DOFs, ``dofs * len(points)``."""
        return self.dofs * len(self.points)

    @property
    def dof_labels(self) -> tuple[str, ...]:
        """``"<point>.<dof>"`` in the matrix's order."""
        return tuple(f"{p}.{d}" for p in self.points for d in POINT_DOFS[self.dofs])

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
