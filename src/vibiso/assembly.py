"""Global mass, stiffness and damping matrices of a :class:`~vibiso.model.System`.

Each isolator's local matrices are turned to global axes (the paper's eq. 7,
``K_x = A K_p A^T`` for translations and rotations alike), then carried to
each body's CoG through the lever arm of its own attachment point and summed
(eqs. 4-6, 31-34 and 56-64 all follow from this one rule).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from .geometry import block_rotation, point_transfer

if TYPE_CHECKING:
    from .model import Isolator, System

__all__ = ["Matrices", "assemble", "global_element", "isolator_gather", "deflection_map"]


@dataclass(frozen=True, eq=False)
class Matrices:
    """The assembled matrices, all ``(ndof, ndof)`` and symmetric.

    The dynamic stiffness at angular frequency ``w`` is
    ``stiffness + 1j * sign(w) * structural + 1j * w * damping - w**2 * mass``:
    hysteretic damping is a loss per cycle, and at 0 Hz there is none, so the
    static limit is the stiffness alone.

    Attributes
    ----------
    mass, stiffness : (ndof, ndof) ndarray
    structural : (ndof, ndof) ndarray
        The structural damping matrix, ``sum(eta_i K_i)``.
    damping : (ndof, ndof) ndarray
        The viscous damping matrix.
    dof_labels : tuple of str
    """

    mass: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    structural: NDArray[np.float64]
    damping: NDArray[np.float64]
    dof_labels: tuple[str, ...]

    def dynamic_stiffness(self, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
        """``(nfreq, ndof, ndof)`` dynamic stiffness at the angular frequencies ``omega``."""
        w = np.asarray(omega, dtype=float)[:, None, None]
        return self.stiffness + 1j * np.sign(w) * self.structural + 1j * w * self.damping \
            - w**2 * self.mass


def global_element(local: NDArray[np.float64], axes: NDArray[np.float64]) -> NDArray[np.float64]:
    """A local 6x6 isolator matrix in global axes: ``B local B^T``, ``B = blockdiag(A, A)``."""
    b = block_rotation(axes)
    return b @ local @ b.T


def isolator_gather(system: System, isolator: Isolator) -> list[tuple[int, float,
                                                                      NDArray[np.float64]]]:
    """How an isolator's deflection is made from body motions.

    Returns
    -------
    list of (body_index, sign, transfer)
        The deflection is ``sum(sign * transfer @ q[body])`` over the entries,
        ``transfer`` being the (6, 6) :func:`~vibiso.geometry.point_transfer`
        of the attachment point.  The ground contributes no entry.
    """
    out = []
    for body_name, point, sign in ((isolator.body_a, isolator.point_a, 1.0),
                                   (isolator.body_b, isolator.point_b, -1.0)):
        if body_name in system.body_index:
            n = system.body_index[body_name]
            out.append((n, sign, point_transfer(point - system.bodies[n].cog)))
    return out


def deflection_map(system: System, isolator: Isolator) -> NDArray[np.float64]:
    """The ``(6, ndof)`` matrix ``L`` with the isolator's deflection ``d = L @ q``.

    ``d`` is in global axes: the motion of ``body_a`` at ``point_a`` minus that
    of ``body_b`` at ``point_b``.  The force and moment the isolator applies to
    ``body_b`` at ``point_b`` are ``K_global @ d`` (and minus that to ``body_a``).
    """
    out = np.zeros((6, system.ndof))
    for n, sign, transfer in isolator_gather(system, isolator):
        out[:, 6 * n:6 * n + 6] += sign * transfer
    return out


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
    for iso in system.isolators:
        k_global = global_element(iso.stiffness, iso.axes)
        c_global = global_element(iso.damping, iso.axes)
        gather = isolator_gather(system, iso)
        for n, s_n, t_n in gather:
            for m, s_m, t_m in gather:
                rows, cols = slice(6 * n, 6 * n + 6), slice(6 * m, 6 * m + 6)
                k_block = s_n * s_m * t_n.T @ k_global @ t_m
                stiffness[rows, cols] += k_block
                structural[rows, cols] += iso.loss_factor * k_block
                damping[rows, cols] += s_n * s_m * t_n.T @ c_global @ t_m
    return Matrices(mass=mass, stiffness=stiffness, structural=structural, damping=damping,
                    dof_labels=system.dof_labels)
