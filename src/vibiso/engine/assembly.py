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
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse
from numpy.typing import NDArray

from ..model.frequency_table import complex_scaling
from .elements import (
    ElementMap,
    complex_stiffness,
    element_dynamic_stiffness,
    element_map,
    element_maps,
    element_stiffness,
    isolator_gather,
    mount_types,
    type_stiffness,
)

if TYPE_CHECKING:
    from ..model.system import Isolator, System

# ElementMap, element_map, isolator_gather and the element stiffness live in
# vibiso.engine.elements; they are re-exported here for existing callers.
__all__ = ["Matrices", "SparseMatrices", "ElementMap", "assemble", "assemble_sparse",
           "sparse_matrices", "element_map", "isolator_gather", "element_stiffness",
           "element_dynamic_stiffness"]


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


def assemble(system: System, maps=None) -> Matrices:
    """Assemble the global matrices of ``system``.

    Parameters
    ----------
    system : System

    Returns
    -------
    Matrices
    """
    ndof = system.ndof
    mass = np.zeros((ndof, ndof))
    for n, body in enumerate(system.bodies):
        mass[6 * n:6 * n + 6, 6 * n:6 * n + 6] = body.mass_matrix
    isolators = system.isolators
    if isolators:
        # every element's G^T K G at once, scattered by one bincount per matrix (the
        # contributions to each entry are summed in isolator order, as a loop would)
        columns, local = element_maps(system) if maps is None else maps
        flat = columns[:, :, None] * ndof + columns[:, None, :]
        keep = (columns[:, :, None] >= 0) & (columns[:, None, :] >= 0)
        local_t = local.transpose(0, 2, 1)
        k = local_t @ np.array([i.stiffness for i in isolators]) @ local
        c = local_t @ np.array([i.damping for i in isolators]) @ local
        eta = np.array([i.loss_factor for i in isolators])[:, None, None]

        def scatter(values):
            return np.bincount(flat[keep], weights=values[keep],
                               minlength=ndof * ndof).reshape(ndof, ndof)

        stiffness, structural, damping = scatter(k), scatter(eta * k), scatter(c)
    else:
        stiffness, structural, damping = (np.zeros((ndof, ndof)) for _ in range(3))
    tabled = [(iso, element_map(system, iso)) for iso in isolators if iso.table is not None]
    return Matrices(mass=mass, stiffness=stiffness, structural=structural, damping=damping,
                    dof_labels=system.dof_labels, tabled=tuple(tabled))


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


def sparse_matrices(system: System, maps=None) -> SparseMatrices:
    """Assemble ``system`` into :class:`SparseMatrices` (the same element rule as
    :func:`assemble`): a body couples only to the bodies its isolators join."""
    rows, cols, mass_values = [], [], []
    for n, body in enumerate(system.bodies):
        dofs = np.arange(6 * n, 6 * n + 6)
        rows.append(np.repeat(dofs, 6))
        cols.append(np.tile(dofs, 6))
        mass_values.append(body.mass_matrix.ravel())
    shape = (system.ndof, system.ndof)
    mass = scipy.sparse.csr_matrix((np.concatenate(mass_values), (
        np.concatenate(rows), np.concatenate(cols))), shape=shape)
    if not system.isolators:
        empty = scipy.sparse.csr_matrix(shape)
        return SparseMatrices(mass, empty, empty, empty)
    # batched: no Python loop over isolators (``maps``: the plan's, if in hand)
    columns, local = element_maps(system) if maps is None else maps
    keep = (columns[:, :, None] >= 0) & (columns[:, None, :] >= 0)
    e_rows = np.broadcast_to(columns[:, :, None], keep.shape)[keep]
    e_cols = np.broadcast_to(columns[:, None, :], keep.shape)[keep]
    local_t = local.transpose(0, 2, 1)

    def total(local_matrices) -> scipy.sparse.csr_matrix:
        values = (local_t @ local_matrices @ local)[keep]
        return scipy.sparse.csr_matrix((values, (e_rows, e_cols)), shape=shape)

    isolators = system.isolators
    stiffness = np.array([iso.stiffness for iso in isolators], dtype=float).reshape(-1, 6, 6)
    loss = np.array([iso.loss_factor for iso in isolators], dtype=float)
    damping = np.array([iso.damping for iso in isolators], dtype=float).reshape(-1, 6, 6)
    tabled = tuple((iso, element_map(system, iso)) for iso in isolators if iso.table is not None)
    static = total(stiffness)
    if np.all(loss == loss[0]):  # one loss factor: eta K, without a second assembly
        structural = static * loss[0]
    else:
        structural = total(loss[:, None, None] * stiffness)
    if not np.any(damping):
        viscous = scipy.sparse.csr_matrix(shape)
    else:
        viscous = total(damping)
    return SparseMatrices(mass=mass, stiffness=static, structural=structural, damping=viscous,
                          tabled=tabled)


def assemble_sparse(system: System):
    """Sparse ``(mass, stiffness)`` (scipy CSR) with every isolator's static stiffness."""
    mats = sparse_matrices(system)
    return mats.mass, mats.stiffness
