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
from numpy.typing import NDArray

from ..model.frequency_table import complex_scaling
from ..model.geometry import block_rotation, point_transfer

if TYPE_CHECKING:
    from ..model.system import Isolator, System

__all__ = ["Matrices", "ElementMap", "assemble", "assemble_sparse", "element_map",
           "isolator_gather", "element_stiffness", "element_dynamic_stiffness"]


@dataclass(frozen=True, eq=False)
class ElementMap:
    """How one isolator's local deflection is made from the system's DOFs.

    Attributes
    ----------
    dofs : (m,) int ndarray
        The DOFs of the bodies it joins (6 for a grounded isolator, else 12).
    local : (6, m) ndarray
        ``d_local = local @ q[dofs]``: deflection along and about p, q, r.
    """

    dofs: NDArray[np.intp]
    local: NDArray[np.float64]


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
        z = self.stiffness + 1j * np.sign(w)[:, None, None] * self.structural \
            + 1j * w[:, None, None] * self.damping - w[:, None, None] ** 2 * self.mass
        for iso, emap in self.tabled:
            change = element_stiffness(iso, w) - _static_complex(iso, w)
            block = emap.local.T @ change @ emap.local
            z[:, emap.dofs[:, None], emap.dofs[None, :]] += block
        return z

    def stiffness_at(self, frequency_hz: float) -> NDArray[np.float64]:
        """The stiffness matrix with every frequency table's real stiffness at one frequency."""
        out = self.stiffness.copy()
        for iso, emap in self.tabled:
            ratio, _ = iso.table.at([frequency_hz], iso.name)
            scale = np.sqrt(ratio[0][:, None] * ratio[0][None, :])
            change = iso.stiffness * scale - iso.stiffness
            out[np.ix_(emap.dofs, emap.dofs)] += emap.local.T @ change @ emap.local
        return out


def _static_complex(iso: Isolator, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
    """``(nfreq, 6, 6)`` the frequency-independent local complex stiffness."""
    return iso.stiffness * (1 + 1j * iso.loss_factor * np.sign(omega))[:, None, None]


def element_stiffness(iso: Isolator, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
    """``(nfreq, 6, 6)`` an isolator's local complex stiffness at angular frequencies ``omega``.

    ``K (1 + i eta sign(w))``, or with a frequency table ``K`` scaled per
    axis by its stiffness ratio and loss factor at each frequency (see
    :func:`vibiso.model.frequency_table.complex_scaling`).  Viscous damping is not
    included.
    """
    w = np.asarray(omega, dtype=float)
    if iso.table is None:
        return _static_complex(iso, w)
    ratio, loss = iso.table.at(w / (2 * np.pi), iso.name)
    return iso.stiffness * complex_scaling(ratio, loss, w)


def element_dynamic_stiffness(iso: Isolator, omega: NDArray[np.float64]
                              ) -> NDArray[np.complex128]:
    """``(nfreq, 6, 6)`` the element's local dynamic stiffness, ``K*(w) + i w C``."""
    w = np.asarray(omega, dtype=float)
    return element_stiffness(iso, w) + 1j * w[:, None, None] * iso.damping


def isolator_gather(system: System, isolator: Isolator) -> list[tuple[int, float,
                                                                      NDArray[np.float64]]]:
    """How an isolator's deflection is made from body motions.

    Returns
    -------
    list of (body_index, sign, transfer)
        The deflection is ``sum(sign * transfer @ q[body])`` over the entries,
        ``transfer`` being the (6, 6) :func:`~vibiso.model.geometry.point_transfer`
        of the point where that body's motion is evaluated: its attachment
        point for the paper's formulation, the elastic centre for a bushing
        (:attr:`~vibiso.model.system.Isolator.force_points`).  The ground
        contributes no entry.  A bushing's two transfers then carry the same
        point, so a rigid motion of both bodies gives no deflection.
    """
    out = []
    on_a, on_b = isolator.force_points
    for body_name, point, sign in ((isolator.body_a, on_a, 1.0),
                                   (isolator.body_b, on_b, -1.0)):
        if body_name in system.body_index:
            n = system.body_index[body_name]
            out.append((n, sign, point_transfer(point - system.bodies[n].cog)))
    return out


def element_map(system: System, isolator: Isolator) -> ElementMap:
    """The isolator's :class:`ElementMap`: its DOFs and local deflection map."""
    gather = isolator_gather(system, isolator)
    dofs = np.concatenate([np.arange(6 * n, 6 * n + 6) for n, _, _ in gather])
    to_local = block_rotation(isolator.axes).T
    local = np.hstack([sign * to_local @ transfer for _, sign, transfer in gather])
    return ElementMap(dofs=dofs, local=local)


def assemble(system: System) -> Matrices:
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
    stiffness, structural, damping = (np.zeros((ndof, ndof)) for _ in range(3))
    tabled = []
    for iso in system.isolators:
        emap = element_map(system, iso)
        block = np.ix_(emap.dofs, emap.dofs)
        k_block = emap.local.T @ iso.stiffness @ emap.local
        stiffness[block] += k_block
        structural[block] += iso.loss_factor * k_block
        damping[block] += emap.local.T @ iso.damping @ emap.local
        if iso.table is not None:
            tabled.append((iso, emap))
    return Matrices(mass=mass, stiffness=stiffness, structural=structural, damping=damping,
                    dof_labels=system.dof_labels, tabled=tuple(tabled))


def assemble_sparse(system: System):
    """Sparse ``(mass, stiffness)`` (scipy CSR) with every isolator's static stiffness.

    The same element rule as :func:`assemble`, for models too large for dense
    matrices: a body couples only to the bodies its isolators join.
    """
    import scipy.sparse

    rows, cols, mass_values, stiffness_values = [], [], [], []
    for n, body in enumerate(system.bodies):
        dofs = np.arange(6 * n, 6 * n + 6)
        rows.append(np.repeat(dofs, 6))
        cols.append(np.tile(dofs, 6))
        mass_values.append(body.mass_matrix.ravel())
    n_mass = len(rows)
    for iso in system.isolators:
        emap = element_map(system, iso)
        rows.append(np.repeat(emap.dofs, len(emap.dofs)))
        cols.append(np.tile(emap.dofs, len(emap.dofs)))
        stiffness_values.append((emap.local.T @ iso.stiffness @ emap.local).ravel())
    shape = (system.ndof, system.ndof)
    mass = scipy.sparse.csr_matrix((np.concatenate(mass_values), (
        np.concatenate(rows[:n_mass]), np.concatenate(cols[:n_mass]))), shape=shape)
    if stiffness_values:
        stiffness = scipy.sparse.csr_matrix((np.concatenate(stiffness_values), (
            np.concatenate(rows[n_mass:]), np.concatenate(cols[n_mass:]))), shape=shape)
    else:
        stiffness = scipy.sparse.csr_matrix(shape)
    return mass, stiffness
