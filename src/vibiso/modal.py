"""Natural frequencies, mode shapes and how the energy of each mode is shared.

The undamped problem ``K phi = w^2 M phi`` (the paper's eq. 66) is solved as a
symmetric-definite generalised eigenproblem, so repeated frequencies (the
two-stage example's groups of six) come out with an M-orthonormal basis.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from .describe import describe_mode
from .errors import RigidBodyModeWarning
from .model import DOF_NAMES

if TYPE_CHECKING:
    from .model import System

__all__ = ["Modes", "solve_modes", "is_rigid", "RIGID_TOLERANCE"]

#: An eigenvalue at most this fraction of the largest one is a rigid-body mode.
RIGID_TOLERANCE = 1e-10


def is_rigid(eigenvalues: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Which generalised eigenvalues of (K, M) are rigid-body (zero-frequency) modes."""
    return eigenvalues <= RIGID_TOLERANCE * max(eigenvalues.max(), 0.0)


@dataclass(frozen=True, eq=False)
class Modes:
    """The modes of a system, ascending in frequency.

    Attributes
    ----------
    frequencies_hz : (nmodes,) ndarray
        Undamped natural frequencies; zero for rigid-body modes.
    shapes : (ndof, nmodes) ndarray
        Mass-normalised: ``shapes.T @ M @ shapes = I``.  Each shape's largest
        component is positive.
    kinetic_energy : (ndof, nmodes) ndarray
        Fraction of each mode's kinetic energy in each DOF,
        ``phi_j (M phi)_j``; every column sums to 1.  A DOF coupled to another
        of the same body by a product of inertia can hold a small negative share.
    body_energy : (nbodies, nmodes) ndarray
        The same summed over each body's six DOFs (never negative).
    descriptions : tuple of str
        Plain-language description of each mode's dominant motion.
    dof_labels, body_names : tuple of str
    """

    frequencies_hz: NDArray[np.float64]
    shapes: NDArray[np.float64]
    kinetic_energy: NDArray[np.float64]
    body_energy: NDArray[np.float64]
    descriptions: tuple[str, ...]
    dof_labels: tuple[str, ...]
    body_names: tuple[str, ...]

    def __len__(self) -> int:
        return len(self.frequencies_hz)

    def dominant_dofs(self, mode: int, share: float = 0.1) -> list[tuple[str, float]]:
        """The DOFs holding at least ``share`` of mode ``mode``'s kinetic energy.

        Returns
        -------
        list of (label, fraction), largest first.
        """
        column = self.kinetic_energy[:, mode]
        order = np.argsort(-column)
        return [(self.dof_labels[j], float(column[j])) for j in order if column[j] >= share]

    def shape(self, mode: int, body: str) -> NDArray[np.float64]:
        """``(6,)`` motion of ``body`` in mode ``mode``, ordered x, y, z, rx, ry, rz."""
        n = self.body_names.index(body)
        return self.shapes[6 * n:6 * n + 6, mode]


def solve_modes(system: System) -> Modes:
    """Natural frequencies and mass-normalised mode shapes of ``system``.

    Warns with :class:`~vibiso.errors.RigidBodyModeWarning` when the model has
    zero-frequency modes (a body or motion with no elastic path to the ground).

    Parameters
    ----------
    system : System

    Returns
    -------
    Modes
    """
    mats = system.matrices
    eigenvalues, shapes = scipy.linalg.eigh(mats.stiffness, mats.mass)
    rigid = is_rigid(eigenvalues)
    if rigid.any():
        shares = np.abs(shapes[:, rigid] * (mats.mass @ shapes[:, rigid])).sum(axis=1)
        moving = [system.dof_labels[j] for j in np.argsort(-shares)[:6] if shares[j] > 1e-6]
        warnings.warn(
            f"{int(rigid.sum())} rigid-body (zero-frequency) mode(s): some motion meets no "
            f"spring; moving DOFs include {', '.join(moving)}",
            RigidBodyModeWarning, stacklevel=3)
    eigenvalues = np.where(rigid, 0.0, eigenvalues)
    # A deterministic sign: each shape's largest component is positive.
    peak = np.argmax(np.abs(shapes), axis=0)
    shapes = shapes * np.sign(shapes[peak, np.arange(shapes.shape[1])])
    energy = shapes * (mats.mass @ shapes)  # columns sum to phi^T M phi = 1
    nbodies = len(system.bodies)
    body_energy = energy.reshape(nbodies, len(DOF_NAMES), -1).sum(axis=1)
    frequencies = np.sqrt(eigenvalues) / (2 * np.pi)
    descriptions = tuple(describe_mode(system, energy[:, k], body_energy[:, k])
                         for k in range(len(frequencies)))
    return Modes(frequencies_hz=frequencies, shapes=shapes, kinetic_energy=energy,
                 body_energy=body_energy, descriptions=descriptions,
                 dof_labels=system.dof_labels,
                 body_names=tuple(b.name for b in system.bodies))
