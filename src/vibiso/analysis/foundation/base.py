"""What a foundation model gives, and what is computed from a :class:`Foundation`.

A foundation model (the protocol :class:`FoundationModel`) knows its DOFs
per point, its number of points and its receptance at those points' DOFs at
any frequency.  One module per model, as scikit-rf has one per medium:

* :mod:`.springs`: uncoupled springs with a loss factor;
* :mod:`.plate`: an infinite thin plate, with or without transfer terms;
* :mod:`.measured`: a table of receptance (or mobility, accelerance) against
  frequency, from arrays or the files read in :mod:`vibiso.io`.

The :class:`~vibiso.model.foundation.Foundation` (a model value) adds what the coupling
needs: the points' labels (and where they are), and so the DOF labels
``"<point>.<dof>"`` of the matrix; :func:`receptance_at` and
:func:`dynamic_stiffness_at` compute from it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...errors import AnalysisError
from .measured import MeasuredReceptance

if TYPE_CHECKING:
    from ...model.foundation import Foundation

__all__ = ["FoundationModel", "receptance_model", "receptance_at", "dynamic_stiffness_at"]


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


def receptance_model(foundation: Foundation) -> FoundationModel:
    """The model that gives a foundation's receptance: its ``model``, or its table as a
    :class:`~.measured.MeasuredReceptance`."""
    if foundation.model is not None:
        return foundation.model
    # without a model a Foundation holds its table (Foundation.__post_init__)
    assert foundation.frequencies_hz is not None and foundation.receptance is not None
    return MeasuredReceptance(foundation.frequencies_hz, foundation.receptance,
                              foundation.dofs, foundation.source)


def receptance_at(foundation: Foundation, frequencies_hz: ArrayLike) -> NDArray[np.complex128]:
    """``(nfreq, n, n)`` receptance of a foundation at the given frequencies (Hz)."""
    f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    out = np.asarray(receptance_model(foundation).receptance_at(f), dtype=complex)
    size = foundation.size
    if out.shape != (len(f), size, size):
        raise AnalysisError(f"the foundation's model gives receptances of shape "
                            f"{out.shape}, not ({len(f)}, {size}, {size})")
    if not np.all(np.isfinite(out)):
        raise AnalysisError("the foundation's model gives receptances that are not finite")
    return out


def dynamic_stiffness_at(foundation: Foundation,
                         frequencies_hz: ArrayLike) -> NDArray[np.complex128]:
    """``(nfreq, n, n)`` ``Z_f = R_f^-1``; an error where the receptance is singular."""
    r = receptance_at(foundation, frequencies_hz)
    try:
        return np.asarray(np.linalg.inv(r), dtype=complex)
    except np.linalg.LinAlgError:
        raise AnalysisError("the foundation's receptance is singular (a rigid direction): "
                            "it has no dynamic stiffness") from None
