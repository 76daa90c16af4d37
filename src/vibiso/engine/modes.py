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

from .assembly import element_map
from .describe import describe_mode
from ..errors import AnalysisError, RigidBodyModeWarning
from ..model.geometry import point_transfer
from ..model.labels import DOF_NAMES

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["Modes", "solve_modes", "is_rigid", "RIGID_TOLERANCE", "EffectiveMass",
           "effective_mass", "strain_energy"]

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
    intermediate_bodies : tuple of str
        The bodies that are intermediate masses of two-stage isolators.
    method : str
        The eigensolver: ``"dense"`` (every mode) or ``"sparse shift-invert"``
        (the lowest ones).
    """

    frequencies_hz: NDArray[np.float64]
    shapes: NDArray[np.float64]
    kinetic_energy: NDArray[np.float64]
    body_energy: NDArray[np.float64]
    descriptions: tuple[str, ...]
    dof_labels: tuple[str, ...]
    body_names: tuple[str, ...]
    intermediate_bodies: tuple[str, ...] = ()
    method: str = "dense"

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

    def _repr_html_(self) -> str:
        """The modes as an HTML table, for Jupyter."""
        from ..notebook import modes_html
        return modes_html(self)


#: Above this many DOFs, or when ``n`` or ``fmax`` is given, the lowest modes are
#: found by a sparse shift-invert eigensolver instead of a dense one.
DENSE_LIMIT = 2000
#: Modes found by default on the sparse path.
SPARSE_DEFAULT_MODES = 30


def solve_modes(system: System, reference_hz: float | None = None, n: int | None = None,
                fmax: float | None = None) -> Modes:
    """Natural frequencies and mass-normalised mode shapes of ``system``.

    Warns with :class:`~vibiso.errors.RigidBodyModeWarning` when the model has
    zero-frequency modes (a body or motion with no elastic path to the ground).

    Parameters
    ----------
    system : System
    reference_hz : float, optional
        Frequency at which isolators with a frequency table take their
        stiffness; default their static stiffness.
    n : int, optional
        Only the ``n`` lowest modes.
    fmax : float, optional
        Only the modes up to ``fmax`` Hz.  With ``n`` or ``fmax``, or more than
        :data:`DENSE_LIMIT` DOFs, a sparse shift-invert solver finds them
        (without ``n`` or ``fmax`` then the lowest :data:`SPARSE_DEFAULT_MODES`).

    Returns
    -------
    Modes
    """
    if n is not None or fmax is not None or system.ndof > DENSE_LIMIT:
        if reference_hz is not None:
            raise AnalysisError("reference_hz goes with the dense solver: leave out n and fmax")
        eigenvalues, shapes, mass = _sparse_modes(system, n, fmax)
        method = "sparse shift-invert"
    else:
        mats = system.matrices
        stiffness = mats.stiffness if reference_hz is None else mats.stiffness_at(reference_hz)
        eigenvalues, shapes = scipy.linalg.eigh(stiffness, mats.mass)
        mass = mats.mass
        method = "dense"
    return _modes(system, eigenvalues, shapes, mass, method)


def _sparse_modes(system: System, n: int | None, fmax: float | None):
    """The lowest modes by shift-invert Lanczos on the sparse matrices."""
    from scipy.sparse.linalg import eigsh

    from .assembly import assemble_sparse

    mass, stiffness = assemble_sparse(system)
    limit = system.ndof - 1
    count = min(n or SPARSE_DEFAULT_MODES, limit)
    # Shift below zero so that K - sigma M is positive definite even with rigid modes.
    sigma = -1e-6 * abs(stiffness.diagonal()).max() / max(mass.diagonal().max(), 1e-300) - 1.0
    while True:
        eigenvalues, shapes = eigsh(stiffness, k=count, M=mass, sigma=sigma, which="LM")
        order = np.argsort(eigenvalues)
        eigenvalues, shapes = eigenvalues[order], shapes[:, order]
        top = np.sqrt(max(eigenvalues[-1], 0.0)) / (2 * np.pi)
        if fmax is None or top > fmax or count >= limit:
            break
        count = min(2 * count, limit)
    if fmax is not None:
        keep = np.sqrt(np.clip(eigenvalues, 0, None)) / (2 * np.pi) <= fmax
        if n is not None:
            keep &= np.arange(len(keep)) < n
        eigenvalues, shapes = eigenvalues[keep], shapes[:, keep]
    # M-normalise (eigsh returns them so already, up to rounding).
    shapes = shapes / np.sqrt(np.einsum("ik,ik->k", shapes, mass @ shapes))
    return eigenvalues, shapes, mass


def _modes(system: System, eigenvalues, shapes, mass, method: str = "dense") -> Modes:
    """Modes from eigenpairs: rigid modes, signs, energies and descriptions."""
    rigid = is_rigid(eigenvalues)
    if rigid.any():
        shares = np.abs(shapes[:, rigid] * (mass @ shapes[:, rigid])).sum(axis=1)
        moving = [system.dof_labels[j] for j in np.argsort(-shares)[:6] if shares[j] > 1e-6]
        warnings.warn(
            f"{int(rigid.sum())} rigid-body (zero-frequency) mode(s): some motion meets no "
            f"spring; moving DOFs include {', '.join(moving)}",
            RigidBodyModeWarning, stacklevel=3)
    eigenvalues = np.where(rigid, 0.0, eigenvalues)
    # A deterministic sign: each shape's largest component is positive.
    peak = np.argmax(np.abs(shapes), axis=0)
    shapes = shapes * np.sign(shapes[peak, np.arange(shapes.shape[1])])
    energy = shapes * (mass @ shapes)  # columns sum to phi^T M phi = 1
    nbodies = len(system.bodies)
    body_energy = energy.reshape(nbodies, len(DOF_NAMES), -1).sum(axis=1)
    frequencies = np.sqrt(eigenvalues) / (2 * np.pi)
    descriptions = tuple(describe_mode(system, energy[:, k], body_energy[:, k])
                         for k in range(len(frequencies)))
    return Modes(frequencies_hz=frequencies, shapes=shapes, kinetic_energy=energy,
                 body_energy=body_energy, descriptions=descriptions,
                 dof_labels=system.dof_labels,
                 body_names=tuple(b.name for b in system.bodies),
                 intermediate_bodies=tuple(b.name for b in system.bodies if b.intermediate_of),
                 method=method)


@dataclass(frozen=True, eq=False)
class EffectiveMass:
    """Effective modal masses for base motion along and about the global axes.

    Attributes
    ----------
    values : (nmodes, 6) ndarray
        kg for x, y, z; kg m^2 for rx, ry, rz about :attr:`about`.
    totals : (6,) ndarray
        What each column sums to over all modes of a model without
        rigid-body modes: the total mass, and the total rotary inertia about
        :attr:`about` (bodies' own inertias plus their parallel-axis terms).
    about : (3,) ndarray
        The reference point of the rotations.
    """

    values: NDArray[np.float64]
    totals: NDArray[np.float64]
    about: NDArray[np.float64]

    @property
    def fractions(self) -> NDArray[np.float64]:
        """``(nmodes, 6)`` each mode's effective mass as a fraction of the total."""
        return self.values / self.totals


def effective_mass(system: System, modes: Modes,
                   about: NDArray[np.float64] | None = None) -> EffectiveMass:
    """Effective modal masses of ``modes`` for base motion in the six directions.

    The base-motion influence vectors ``R`` (ndof, 6) move every body rigidly
    with a unit translation or rotation of the foundation about ``about``;
    mode k's participation is ``phi_k^T M R`` and its effective mass the
    square of that (shapes are mass-normalised).

    Parameters
    ----------
    system : System
    modes : Modes
        The system's modes (all of them, for the sums to reach the totals).
    about : (3,) array_like, optional
        Reference point for the rotations; default the system's CoG.
    """
    mats = system.matrices
    bodies = system.bodies
    if about is None:
        about = sum(b.mass * b.cog for b in bodies) / system.total_mass
    about = np.asarray(about, dtype=float)
    influence = np.vstack([point_transfer(b.cog - about) for b in bodies])
    participation = modes.shapes.T @ mats.mass @ influence
    totals = np.diag(influence.T @ mats.mass @ influence).copy()
    return EffectiveMass(values=participation**2, totals=totals, about=about)


def strain_energy(system: System, modes: Modes) -> NDArray[np.float64]:
    """``(nisolators, nmodes)`` share of each mode's strain energy in each isolator.

    Each column sums to 1 for a mode with non-zero frequency (the isolators'
    energies ``d^T K_e d / 2`` add up to the mode's ``omega^2 / 2``); a
    rigid-body mode's column is zero.
    """
    energy = np.empty((len(system.isolators), len(modes)))
    for n, iso in enumerate(system.isolators):
        emap = element_map(system, iso)
        d = emap.local @ modes.shapes[emap.dofs]
        energy[n] = np.einsum("ik,ij,jk->k", d, iso.stiffness, d)
    total = energy.sum(axis=0)
    return np.divide(energy, total, out=np.zeros_like(energy), where=total > 0)
