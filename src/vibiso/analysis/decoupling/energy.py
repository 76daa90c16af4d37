"""How each mode's kinetic energy is shared among the DOFs, in a chosen frame, and its purity.

A body's motion in mode k is ``phi`` (CoG translation and rotation, global
axes) and its momentum ``M phi`` (``M`` the body's mass matrix at its CoG).
In a frame with axes ``A`` (columns), both are turned by ``B = blockdiag(A, A)``:
``psi = B^T phi`` and ``B^T M phi = M_f psi`` with ``M_f = B^T M B``.  The
energy share of DOF j is the product of its velocity and its momentum,

    e_j = psi_j (M_f psi)_j,

which is the rule of :attr:`vibiso.engine.modes.Modes.kinetic_energy`
(``phi_j (M phi)_j``) in the new axes, and the same numbers in the global
frame.  The shares of a body sum to ``psi^T M_f psi = phi^T M phi`` (``B`` is
orthogonal), so every mode's column still sums to 1.  A cross term
``psi_i M_f[i, j] psi_j`` (a product of inertia in that frame) is split
equally between DOF i and DOF j; in the principal frame there is none and
every share is ``m_j psi_j^2 >= 0``.  At the CoG a body's mass couples no
translation to a rotation, so translations and rotations never share a term.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...engine.modes import solve_modes
from ...engine.plan import Plan, plan_for
from ...errors import AnalysisError, did_you_mean
from ...model.geometry import block_rotation
from ..response import default_outputs
from .frames import frame_axes

if TYPE_CHECKING:
    from ...engine.modes import Modes
    from ...model.system import System

__all__ = ["FrameEnergy", "Purity", "frame_energy", "purity"]


@dataclass(frozen=True, eq=False)
class FrameEnergy:
    """Each mode's kinetic energy per DOF, with each body's DOFs along a chosen frame.

    Attributes
    ----------
    kinetic_energy : (ndof, nmodes) ndarray
        Fraction of each mode's kinetic energy in each DOF; every column sums
        to 1.  Row ``"<body>.x"`` is the translation along the body's frame
        axis 1, ``"<body>.rx"`` the rotation about it, and so on.
    frequencies_hz : (nmodes,) ndarray
    dof_labels, body_names : tuple of str
    axes : (nbodies, 3, 3) ndarray
        Each body's frame axes (columns, global coordinates); the global axes
        for intermediate masses.
    frame : str
        ``"global"``, ``"principal"``, ``"tra"`` or ``"user"``.
    method : str
        The eigen-solver of the modes (``Modes.method``).
    """

    kinetic_energy: NDArray[np.float64]
    frequencies_hz: NDArray[np.float64]
    dof_labels: tuple[str, ...]
    body_names: tuple[str, ...]
    axes: NDArray[np.float64]
    frame: str
    method: str

    def row(self, dof: str) -> NDArray[np.float64]:
        """``(nmodes,)`` energy fraction of DOF ``dof`` (a label) in each mode."""
        return self.kinetic_energy[_dof_index(self.dof_labels, dof)]


@dataclass(frozen=True, eq=False)
class Purity:
    """How purely each named DOF's dominant mode moves in that DOF.

    Attributes
    ----------
    dofs : tuple of str
        The DOF labels asked for.
    values : (ndofs,) ndarray
        For each DOF, the largest fraction of a mode's kinetic energy it holds
        (in the frame): 1 when some mode moves in that DOF alone.
    modes : (ndofs,) int ndarray
        The mode (0-based) holding it, the one "dominated" by the DOF.
    frequencies_hz : (ndofs,) ndarray
        That mode's natural frequency.
    frame : str
    method : str
        The eigen-solver of the modes.
    """

    dofs: tuple[str, ...]
    values: NDArray[np.float64]
    modes: NDArray[np.intp]
    frequencies_hz: NDArray[np.float64]
    frame: str
    method: str

    @property
    def minimum(self) -> float:
        """The smallest purity of the DOFs: the one to raise."""
        return float(self.values.min())


def _dof_index(labels: tuple[str, ...], dof: object) -> int:
    if not isinstance(dof, str) or dof not in labels:
        hint = did_you_mean(dof, labels) if isinstance(dof, str) else ""
        raise AnalysisError(f"unknown DOF {dof!r}{hint}; a DOF is \"<body>.<x|y|z|rx|ry|rz>\", "
                            f"e.g. {labels[0]!r}")
    return labels.index(dof)


def frame_energy(system: System, modes: Modes | None = None, *, frame: str | ArrayLike = "global",
                 torque_axis: ArrayLike | str | None = None,
                 plan: Plan | None = None) -> FrameEnergy:
    """The kinetic-energy distribution of ``modes`` with each body's DOFs along ``frame``.

    Each body that is not an intermediate mass is taken in its own frame:
    its principal axes of inertia (``"principal"``), its torque-roll-axis frame
    (``"tra"``, axis 1 along the TRA; :func:`~.frames.torque_roll_axis`), or
    the given axes; intermediate masses stay in the global axes.  The global
    frame gives :attr:`Modes.kinetic_energy` itself.  See the module docstring
    for how cross terms are split.

    Parameters
    ----------
    system : System
    modes : Modes, optional
        Modes of ``system``; by default ``solve_modes(system)``.
    frame : {"global", "principal", "tra"} or (3, 3) array_like
        A named frame, or three direction vectors (rows; orthonormalised in
        order, see :func:`~.frames.frame_axes`).
    torque_axis : (3,) array_like or {"x", "y", "z"}, optional
        The torque direction, for ``frame="tra"``.

    Returns
    -------
    FrameEnergy
    """
    plan = plan_for(system, plan)
    modes = solve_modes(system, plan=plan) if modes is None else modes
    if tuple(modes.dof_labels) != tuple(system.dof_labels):
        raise AnalysisError("modes: these are not the modes of this system (their DOF labels "
                            "differ); pass solve_modes(system)")
    name = frame if isinstance(frame, str) else "user"
    axes = np.empty((len(system.bodies), 3, 3))
    for n, body in enumerate(system.bodies):
        axes[n] = np.eye(3) if body.intermediate_of else frame_axes(
            system, body.name, frame, torque_axis=torque_axis, plan=plan)
    result = partial(FrameEnergy, frequencies_hz=modes.frequencies_hz,
                     dof_labels=modes.dof_labels, body_names=modes.body_names, axes=axes,
                     frame=name, method=modes.method)
    if name == "global":
        return result(kinetic_energy=modes.kinetic_energy.copy())
    # M is block-diagonal, one body's mass_matrix per block (engine/assembly.py)
    energy = np.empty_like(modes.shapes)
    for n, body in enumerate(system.bodies):
        block = slice(6 * n, 6 * n + 6)
        turn = block_rotation(axes[n]).T
        shape = modes.shapes[block]
        energy[block] = (turn @ shape) * (turn @ (body.mass_matrix @ shape))
    return result(kinetic_energy=energy)


def purity(system: System, modes: Modes | None = None,
           dofs: str | Sequence[str] | None = None, *,
           frame: str | ArrayLike = "global",
           torque_axis: ArrayLike | str | None = None, plan: Plan | None = None) -> Purity:
    """The kinetic-energy purity of the modes dominated by the DOFs ``dofs``.

    For each DOF ``d``: ``max over modes k of E[d, k]``, where ``E`` is
    :func:`frame_energy` in ``frame`` (the fraction of mode k's kinetic energy
    in ``d``), and the mode ``k`` that attains it.  1 means that mode moves in
    ``d`` alone; two DOFs coupled into one pair of modes share, at worst, 0.5.
    Within a group of repeated frequencies the modes are any basis of their
    space, and so is the purity.

    Parameters
    ----------
    system : System
    modes : Modes, optional
        Modes of ``system``; by default ``solve_modes(system)``.
    dofs : str or sequence of str, optional
        DOF labels, e.g. ``["machine.y", "machine.rx"]``; by default the DOFs
        of every body that is not an intermediate mass
        (:func:`~vibiso.analysis.response.default_outputs`).
    frame, torque_axis
        As for :func:`frame_energy`.

    Returns
    -------
    Purity
    """
    plan = plan_for(system, plan)
    modes = solve_modes(system, plan=plan) if modes is None else modes
    dofs = default_outputs(system) if dofs is None else dofs
    names = (dofs,) if isinstance(dofs, str) else tuple(dofs)
    if not names:
        raise AnalysisError('dofs: give at least one DOF label, e.g. "machine.z"')
    rows = [_dof_index(system.dof_labels, dof) for dof in names]
    energy = frame_energy(system, modes, frame=frame, torque_axis=torque_axis, plan=plan)
    if not len(modes):
        raise AnalysisError("modes: there are no modes to judge")
    table = energy.kinetic_energy[rows]
    best = np.argmax(table, axis=1)
    return Purity(dofs=names, values=table[np.arange(len(rows)), best], modes=best,
                  frequencies_hz=modes.frequencies_hz[best], frame=energy.frame,
                  method=modes.method)
