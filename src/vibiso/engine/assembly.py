"""Global mass, stiffness and damping matrices of a :class:`~vibiso.model.system.System`.

Each isolator's local matrices are turned to global axes (the paper's eq. 7,
``K_x = A K_p A^T`` for translations and rotations alike), then carried to
each body's CoG through the lever arm of its own attachment point and summed
(eqs. 4-6, 31-34 and 56-64 all follow from this one rule).  In code the rule
is one map per isolator, :class:`ElementMap`, from the DOFs of the bodies it
joins to its local deflection; every element matrix is ``G^T K_local G``.
A bushing (``formulation="bushing"``) is the same rule with both bodies'
motions evaluated at its elastic centre instead of at their own points
(:attr:`~vibiso.model.system.Isolator.force_points`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, overload

import numpy as np
import scipy.sparse
from numpy.typing import NDArray

from ..model.frequency_table import complex_scaling
from .elements import (
    ElementMap,
    complex_stiffness,
    element_map,
    element_maps,
    mount_types,
    type_stiffness,
)

if TYPE_CHECKING:
    from ..model.system import Isolator, System

__all__ = ["Matrices", "SparseMatrices", "Maps", "assemble", "scatter"]

#: The batched element maps ``(columns, local)`` of :func:`~vibiso.engine.elements.element_maps`.
Maps = tuple[NDArray[np.intp], NDArray[np.float64]]


@dataclass(frozen=True, eq=False)
class Matrices:
    """The assembled matrices, all ``(ndof, ndof)`` and symmetric.

    The dynamic stiffness at angular frequency ``w`` is
    ``stiffness + 1j * sign(w) * structural + 1j * w * damping - w**2 * mass``:
    hysteretic damping is a loss per cycle, and at 0 Hz there is none, so the
    static limit is the stiffness alone.  Isolators with a frequency table
    then have their static complex stiffness replaced by the table's.

    Attributes
    ----------
    mass, stiffness : (ndof, ndof) ndarray
        ``stiffness`` uses every isolator's static stiffness.
    structural : (ndof, ndof) ndarray
        The structural damping matrix, ``sum(eta_i K_i)``.
    damping : (ndof, ndof) ndarray
        The viscous damping matrix.
    dof_labels : tuple of str
    tabled : tuple of (Isolator, ElementMap)
        The isolators with a frequency table.
    """

    mass: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    structural: NDArray[np.float64]
    damping: NDArray[np.float64]
    dof_labels: tuple[str, ...]
    tabled: tuple[tuple[Isolator, ElementMap], ...] = ()

    def dynamic_stiffness(self, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
        """``(nfreq, ndof, ndof)`` dynamic stiffness at the angular frequencies ``omega``."""
        w = np.asarray(omega, dtype=float)
        z = complex_stiffness(self.stiffness, self.structural, self.damping, w) \
            - w[:, None, None] ** 2 * self.mass
        for _iso, emap, change in _table_changes(self.tabled, w):
            z[:, emap.dofs[:, None], emap.dofs[None, :]] += emap.local.T @ change @ emap.local
        return z

    def stiffness_at(self, frequency_hz: float) -> NDArray[np.float64]:
        """The stiffness matrix with every frequency table's real stiffness at one frequency."""
        out = self.stiffness.copy()
        if not self.tabled:
            return out
        for iso, emap in self.tabled:
            assert iso.table is not None  # tabled holds the isolators with a table
            ratio, _ = iso.table.at([frequency_hz], iso.name)
            # the table's congruence scaling without its loss: real, symmetric
            scale = complex_scaling(ratio, np.zeros_like(ratio), np.ones(1))[0].real
            change = iso.stiffness * scale - iso.stiffness
            out[np.ix_(emap.dofs, emap.dofs)] += emap.local.T @ change @ emap.local
        return out


def _table_changes(tabled, omega):
    """Per tabled isolator, its table's ``K*(w)`` minus the constant ``K (1 + i eta sign(w))``
    that the assembled matrices hold: ``(isolator, map, (nfreq, 6, 6) change)``."""
    if not tabled:
        return []
    isolators = [iso for iso, _ in tabled]
    types = mount_types(isolators)
    table_part = type_stiffness(types.representatives, omega)
    out = []
    for (iso, emap), t in zip(tabled, types.type_of):
        constant = complex_stiffness(iso.stiffness, iso.loss_factor * iso.stiffness,
                                     iso.damping, omega)
        out.append((iso, emap, table_part[t] - constant))
    return out


@dataclass(frozen=True, eq=False)
class SparseMatrices:
    """The assembled matrices as scipy CSR, for models too large for dense ones.

    Attributes are those of :class:`Matrices`.
    """

    mass: scipy.sparse.csr_matrix
    stiffness: scipy.sparse.csr_matrix
    structural: scipy.sparse.csr_matrix
    damping: scipy.sparse.csr_matrix
    tabled: tuple[tuple[Isolator, ElementMap], ...] = ()

    def dynamic_stiffness(self, omega: float) -> scipy.sparse.csc_matrix:
        """The ``(ndof, ndof)`` sparse dynamic stiffness at one angular frequency."""
        w = float(omega)
        z = complex_stiffness(self.stiffness, self.structural, self.damping, w) - w**2 * self.mass
        changes = _table_changes(self.tabled, np.array([w]))
        if changes:
            rows = np.concatenate([np.repeat(e.dofs, len(e.dofs)) for _, e, _ in changes])
            cols = np.concatenate([np.tile(e.dofs, len(e.dofs)) for _, e, _ in changes])
            values = np.concatenate([(e.local.T @ c[0] @ e.local).ravel()
                                     for _, e, c in changes])
            z = z + scipy.sparse.csr_matrix((values, (rows, cols)), shape=z.shape)
        return z.tocsc()


@overload
def assemble(system: System, *, sparse: Literal[False] = ..., maps: Maps | None = None
             ) -> Matrices: ...
@overload
def assemble(system: System, *, sparse: Literal[True], maps: Maps | None = None
             ) -> SparseMatrices: ...
def assemble(system: System, *, sparse: bool = False, maps: Maps | None = None
             ) -> Matrices | SparseMatrices:
    """Assemble the global matrices of ``system``: the one assembly.

    Every matrix is built from the same COO triplets: each body's mass block, and
    each element's ``G^T K G`` at its :func:`~vibiso.engine.elements.element_maps`
    columns (the contributions to each entry summed in isolator order).  The
    dense form scatters them into arrays, the sparse form into CSR matrices; a
    sparse model never builds the dense one.

    Parameters
    ----------
    system : System
    sparse : bool
        Return :class:`SparseMatrices` (scipy CSR) instead of dense :class:`Matrices`.
    maps : tuple of ndarray, optional
        The system's :func:`~vibiso.engine.elements.element_maps`, if in hand (a
        :class:`~vibiso.engine.plan.Plan` holds them).

    Returns
    -------
    Matrices or SparseMatrices
    """
    isolators = system.isolators
    nbodies = len(system.bodies)
    body_dofs = 6 * np.arange(nbodies)[:, None] + np.arange(6)          # (nbodies, 6)
    mass = _build(system.ndof, np.repeat(body_dofs, 6, axis=1).ravel(),
                  np.tile(body_dofs, (1, 6)).ravel(),
                  np.array([b.mass_matrix for b in system.bodies], dtype=float).ravel(), sparse)
    if isolators and maps is None:
        maps = element_maps(system)
    triplets = _triplets(system, maps)
    local = maps[1] if isolators and maps is not None else np.zeros((0, 6, 12))
    local_t = local.transpose(0, 2, 1)

    def total(local_matrices):
        blocks = local_t @ local_matrices @ local if len(local_matrices) else local_matrices
        return scatter(system, blocks, sparse=sparse, triplets=triplets)

    stiffness = np.array([iso.stiffness for iso in isolators], dtype=float).reshape(-1, 6, 6)
    loss = np.array([iso.loss_factor for iso in isolators], dtype=float)
    damping = np.array([iso.damping for iso in isolators], dtype=float).reshape(-1, 6, 6)
    static = total(stiffness)
    if len(loss) and np.all(loss == loss[0]):  # one loss factor: eta K, no second scatter
        structural = static * loss[0]
    else:
        structural = total(loss[:, None, None] * stiffness)
    viscous = total(damping if np.any(damping) else damping[:0])
    tabled = tuple((iso, element_map(system, n, maps=maps)) for n, iso in enumerate(isolators)
                   if iso.table is not None)
    if sparse:
        return SparseMatrices(mass=mass, stiffness=static, structural=structural,
                              damping=viscous, tabled=tabled)
    return Matrices(mass=mass, stiffness=static, structural=structural, damping=viscous,
                    dof_labels=system.dof_labels, tabled=tabled)


def scatter(system: System, blocks: NDArray[np.float64], *, sparse: bool = False,
            triplets: tuple[NDArray, NDArray, NDArray] | None = None,
            maps: Maps | None = None):
    """``(ndof, ndof)`` the element matrices ``blocks`` ``(nisolators, 12, 12)``, in the
    columns of :func:`~vibiso.engine.elements.element_maps` (the ground's dropped),
    summed in isolator order: an ndarray, or scipy CSR with ``sparse``.

    The assembly's one scatter: :func:`assemble` sums ``G^T K G`` with it, the rigid-body
    search its direction matrix and the tangent its derivatives.  ``triplets`` are
    ``_triplets(system)``, when already known; ``maps`` the element maps they come from.
    """
    if not len(blocks):  # no element (or, for the zero damping, none asked for)
        empty = np.zeros(0, dtype=np.intp)
        return _build(system.ndof, empty, empty, np.zeros(0), sparse)
    keep, rows, cols = _triplets(system, maps) if triplets is None else triplets
    return _build(system.ndof, rows, cols, blocks[keep], sparse)


def _triplets(system: System, maps: Maps | None = None) -> tuple[NDArray, NDArray, NDArray]:
    """``(keep, rows, cols)``: which entries of the ``(nisolators, 12, 12)`` element
    blocks fall on a body's DOF, and their rows and columns in the global matrices."""
    if not system.isolators:
        empty = np.zeros(0, dtype=np.intp)
        return np.zeros((0, 12, 12), dtype=bool), empty, empty
    columns, _ = element_maps(system) if maps is None else maps
    keep = (columns[:, :, None] >= 0) & (columns[:, None, :] >= 0)
    rows = np.broadcast_to(columns[:, :, None], keep.shape)[keep]
    cols = np.broadcast_to(columns[:, None, :], keep.shape)[keep]
    return keep, rows, cols


def _build(ndof: int, rows: NDArray[np.intp], cols: NDArray[np.intp],
           values: NDArray[np.float64], sparse: bool):
    """COO triplets summed into a dense ``(ndof, ndof)`` array or a CSR matrix."""
    if sparse:
        return scipy.sparse.csr_matrix((values, (rows, cols)), shape=(ndof, ndof))
    return np.bincount(rows * ndof + cols, weights=values,
                       minlength=ndof * ndof).reshape(ndof, ndof)
