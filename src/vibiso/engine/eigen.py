"""The one dense eigen-solution of vibiso: all eigenpairs of ``(K, M)``.

The rigid-body modes are not found from the eigenvalues: they are the motions
that meet no stiffness (:mod:`vibiso.engine.rigid`), removed exactly before
the elastic modes are solved for.  The solver plan keeps one solution per
``reference_hz`` (:meth:`vibiso.engine.plan.Plan.eigenpairs`); the modes
(:func:`vibiso.engine.modes.solve_modes`) and the modal solver paths take their
eigenvalues and shapes from there.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from .assembly import Matrices, assemble
from .rigid import RigidMotions, rigid_motions, stiffness_root

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["Eigenpairs", "solve_eigenpairs", "SPREAD_LIMIT"]

#: Largest ratio of the elastic eigenvalues for which the dense eigen-solution is
#: used (its lowest eigenvalue then keeps about 11 digits); above it, the SVD of
#: the stiffness square root.
SPREAD_LIMIT = 1e5


@dataclass(frozen=True, eq=False)
class Eigenpairs:
    """The undamped eigen-solution, ascending, with the rigid-body modes first.

    Attributes
    ----------
    eigenvalues : (nmodes,) ndarray
        ``w^2`` (rad^2/s^2); exactly zero for the rigid-body modes.
    shapes : (ndof, nmodes) ndarray
        M-orthonormal.
    nrigid : int
    method : str
        ``"dense"``, ``"dense square-root"`` or ``"sparse shift-invert"``.
    rigid : RigidMotions
        The rigid-body modes and the groups of bodies that carry them.
    """

    eigenvalues: NDArray[np.float64]
    shapes: NDArray[np.float64]
    nrigid: int
    method: str
    rigid: RigidMotions


def _mass_roots(system: System) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(L, L^-T)`` for the (block-diagonal) mass matrix ``M = L L^T``, a body at a time."""
    ndof = system.ndof
    lower = np.linalg.cholesky(np.array([b.mass_matrix for b in system.bodies]))
    inverse_t = np.linalg.inv(lower).transpose(0, 2, 1)
    out, out_inv = np.zeros((ndof, ndof)), np.zeros((ndof, ndof))
    for k in range(len(system.bodies)):
        out[6 * k:6 * k + 6, 6 * k:6 * k + 6] = lower[k]
        out_inv[6 * k:6 * k + 6, 6 * k:6 * k + 6] = inverse_t[k]
    return out, out_inv


def solve_eigenpairs(system: System, reference_hz: float | None = None, *,
                     matrices: Matrices | None = None,
                     rigid: RigidMotions | None = None) -> Eigenpairs:
    """All eigenpairs of ``(K, M)``, rigid-body modes exact and first.

    The one dense eigen-solution of vibiso: the modes and the modal solver
    paths take their eigenvalues and shapes from here.  The rigid-body modes
    ``Z`` come from :func:`vibiso.engine.rigid.rigid_motions` with eigenvalue
    exactly 0; the elastic modes are solved for in the M-orthogonal
    complement of ``Z``, by a dense symmetric eigen-solution, or when their
    eigenvalues spread over more than :data:`SPREAD_LIMIT` by the SVD of the
    stiffness square root (``"dense square-root"``), which keeps the relative
    accuracy of the lowest ones.

    Parameters
    ----------
    system : System
    reference_hz : float, optional
        Frequency at which isolators with a frequency table take their stiffness.
    matrices : Matrices, optional
        ``system``'s assembled matrices, if in hand (:attr:`Plan.matrices`).
    rigid : RigidMotions, optional
        Its rigid-body motions, if in hand (:attr:`Plan.rigid`).

    Returns
    -------
    Eigenpairs
    """
    mats = assemble(system) if matrices is None else matrices
    stiffness = mats.stiffness if reference_hz is None else mats.stiffness_at(reference_hz)
    rigid = rigid_motions(system) if rigid is None else rigid
    basis = rigid.basis
    nrigid = basis.shape[1]
    lower, to_shapes = _mass_roots(system)
    # y = L^T q: the mass becomes the identity and the rigid modes L^T Z orthonormal;
    # the elastic modes are q = L^-T Q2 y with Q2 the orthogonal complement of L^T Z.
    if nrigid:
        q, _ = scipy.linalg.qr(lower.T @ basis)
        to_shapes = to_shapes @ q[:, nrigid:]
    method = "dense"
    values = np.zeros(0)
    vectors = np.zeros((to_shapes.shape[1], 0))
    if to_shapes.shape[1]:
        standard = to_shapes.T @ stiffness @ to_shapes
        values, vectors = np.linalg.eigh((standard + standard.T) / 2)
        if values[0] <= 0 or values[-1] > SPREAD_LIMIT * values[0]:
            root = stiffness_root(system, reference_hz) @ to_shapes
            _, singular, right = np.linalg.svd(root, full_matrices=False)
            if len(singular) < to_shapes.shape[1]:  # fewer isolator rows than DOFs
                singular = np.r_[singular, np.zeros(to_shapes.shape[1] - len(singular))]
                right = np.vstack([right, scipy.linalg.null_space(right).T])
            values, vectors = singular[::-1] ** 2, right[::-1].T
            method = "dense square-root"
    eigenvalues = np.r_[np.zeros(nrigid), values]
    shapes = np.hstack([basis, to_shapes @ vectors])
    return Eigenpairs(eigenvalues=eigenvalues, shapes=shapes, nrigid=nrigid, method=method,
                      rigid=rigid)
