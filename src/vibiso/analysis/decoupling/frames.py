"""Frames for judging decoupling: a body's principal axes, its torque-roll axis, a user frame.

Every frame here is an orthonormal, right-handed set of three axes through a
body's CoG, given as the columns of a (3, 3) array in global coordinates.  The
"body" is one body of the system, or, with ``body=None``, the whole system
moving as one rigid body about its CoG (its mass and inertia summed by the
parallel-axis rule, the way :func:`vibiso.engine.modes.effective_mass` does).

Products of inertia: vibiso's model file gives ``Ixy = integral of x*y dm``
and the tensor holds ``-Ixy`` off the diagonal (:class:`~vibiso.model.system.RigidBody`).
Everything here works on the tensor, so the convention enters only where a
body is built.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...engine.plan import Plan, plan_for
from ...errors import AnalysisError, did_you_mean
from ...model.geometry import point_transfer

if TYPE_CHECKING:
    from ...model.system import System

__all__ = ["FRAMES", "SYSTEM", "PrincipalAxes", "TorqueRollAxis", "principal_axes",
           "torque_roll_axis", "frame_axes", "rigid_matrices", "aligned_eigh"]

#: The named frames; a user frame is given as three direction vectors instead.
FRAMES = ("global", "principal", "tra")
#: How the whole system, moving as one rigid body, is named in results.
SYSTEM = "system"
#: Axes closer than this (the sine of the angle) are degenerate.
_PARALLEL = 1e-9


@dataclass(frozen=True, eq=False)
class PrincipalAxes:
    """The principal axes of inertia of a body (or of the whole system) about its CoG.

    Attributes
    ----------
    body : str
        The body's name, or ``"system"`` for the whole system as one rigid body.
    point : (3,) ndarray
        The CoG (m, global).
    moments : (3,) ndarray
        Principal moments of inertia (kg m^2), in the order of :attr:`axes`.
    axes : (3, 3) ndarray
        Columns: the principal axes in global coordinates, right-handed, column
        ``i`` the one nearest the global axis ``i`` (so ``x``, ``y``, ``z`` keep
        their meaning when the products of inertia are small), pointing its way.
    method : str
        ``"symmetric eigen-solution"``.
    """

    body: str
    point: NDArray[np.float64]
    moments: NDArray[np.float64]
    axes: NDArray[np.float64]
    method: str = "symmetric eigen-solution"


@dataclass(frozen=True, eq=False)
class TorqueRollAxis:
    """The axis about which a free rigid body starts to rotate under a pure torque.

    A free body at rest, given a torque ``T`` about its CoG, starts to rotate with
    angular acceleration ``I^-1 T`` and its CoG does not move: the torque-roll axis
    (TRA) is the line through the CoG along ``I^-1 T``.  It lies along ``T`` only
    when ``T`` is along a principal axis.

    Attributes
    ----------
    body : str
        The body's name, or ``"system"``.
    point : (3,) ndarray
        The CoG, a point of the axis (m, global).
    torque : (3,) ndarray
        The unit torque direction (global).
    direction : (3,) ndarray
        The unit direction of the axis, on the torque's side (``direction @ torque > 0``).
    angle_deg : float
        The angle between the axis and the torque.
    frame : (3, 3) ndarray
        The TRA frame, columns: axis 1 along the TRA; axis 3 the global z made
        perpendicular to it (the global y when the TRA is within 25 deg of z);
        axis 2 completes a right-handed frame.
    method : str
        ``"inverse inertia"``.
    """

    body: str
    point: NDArray[np.float64]
    torque: NDArray[np.float64]
    direction: NDArray[np.float64]
    angle_deg: float
    frame: NDArray[np.float64]
    method: str = "inverse inertia"


def rigid_matrices(system: System, body: str | None, *, plan: Plan | None = None
                   ) -> tuple[str, NDArray[np.float64], NDArray[np.float64],
                              NDArray[np.float64]]:
    """``(name, cog, mass, stiffness)`` of one body, or of the whole system as a rigid body.

    For a body: its (6, 6) mass matrix and the (6, 6) diagonal block of the
    assembled stiffness at its CoG, that is the stiffness of the isolators acting
    on it with the ground rigid and every other body held fixed.  For ``None``:
    the system moving as one rigid body about its CoG, ``R^T M R`` and ``R^T K R``
    with ``R`` the rigid transfer of every body's CoG (the stiffness of the
    isolators to the ground; those between two bodies are strained only when
    their points differ).  Both in global axes.
    """
    mats = plan_for(system, plan).matrices
    if body is None:
        about = np.asarray(sum(b.mass * b.cog for b in system.bodies) / system.total_mass)
        rigid = np.vstack([point_transfer(b.cog - about) for b in system.bodies])
        return (SYSTEM, about, rigid.T @ mats.mass @ rigid, rigid.T @ mats.stiffness @ rigid)
    if not isinstance(body, str) or body not in system.body_index:
        names = [b.name for b in system.bodies]
        hint = did_you_mean(body, names) if isinstance(body, str) else ""
        raise AnalysisError(f"unknown body {body!r}{hint}; the bodies are "
                            f"{', '.join(names)}, or None for the whole system")
    n = system.body_index[body]
    block = slice(6 * n, 6 * n + 6)
    return (body, system.bodies[n].cog.copy(), mats.mass[block, block].copy(),
            mats.stiffness[block, block].copy())


def aligned_eigh(matrix: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Eigenvalues and eigenvectors of a symmetric (3, 3) matrix, in a deterministic frame.

    Column ``i`` of the vectors is the one nearest the global axis ``i`` and points
    its way, and the frame is right-handed.  Where eigenvalues are equal (an
    axisymmetric body), the basis of their eigenspace is made of the global axes
    projected onto it, so a diagonal matrix gives the global axes.

    Returns
    -------
    values : (3,) ndarray
    vectors : (3, 3) ndarray
        Columns.
    """
    a = np.asarray(matrix, dtype=float)
    values, vectors = np.linalg.eigh((a + a.T) / 2)
    scale = max(float(np.abs(values).max()), np.finfo(float).tiny)
    start = 0
    for end in range(1, 4):
        if end == 3 or values[end] - values[end - 1] > 1e-9 * scale:
            if end - start > 1:
                basis = vectors[:, start:end]
                projector = basis @ basis.T
                picked = np.argsort(-np.linalg.norm(projector, axis=0), kind="stable")
                q, _ = np.linalg.qr(projector[:, np.sort(picked[:end - start])])
                vectors[:, start:end] = q
            start = end
    best = max(itertools.permutations(range(3)),
               key=lambda p: sum(abs(vectors[i, p[i]]) for i in range(3)))
    axes = vectors[:, best].copy()
    values = values[list(best)]
    signs = np.where(np.diag(axes) < 0, -1.0, 1.0)
    axes *= signs
    if np.linalg.det(axes) < 0:
        weakest = int(np.argmin(np.abs(np.diag(axes))))
        axes[:, weakest] *= -1
    return values, axes


def principal_axes(system: System, body: str | None = None, *,
                   plan: Plan | None = None) -> PrincipalAxes:
    """The principal axes of inertia of ``body`` about its CoG.

    Parameters
    ----------
    system : System
    body : str, optional
        A body's name; None (the default) for the whole system as one rigid body.

    Returns
    -------
    PrincipalAxes
    """
    plan = plan_for(system, plan)
    name, cog, mass, _ = rigid_matrices(system, body, plan=plan)
    moments, axes = aligned_eigh(mass[3:, 3:])
    return PrincipalAxes(body=name, point=cog, moments=moments, axes=axes)


def _direction(value: object, key: str) -> NDArray[np.float64]:
    """A unit 3-vector from a vector or an axis name "x", "y", "z"."""
    if isinstance(value, str):
        if value not in ("x", "y", "z"):
            raise AnalysisError(f'{key}: unknown axis "{value}"; give "x", "y", "z" or a '
                                "3-vector (global axes)")
        return np.eye(3)["xyz".index(value)]
    try:
        vec = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise AnalysisError(f"{key}: expected a 3-vector (global axes) or \"x\", \"y\", \"z\", "
                            f"got {value!r}") from None
    if vec.shape != (3,) or not np.all(np.isfinite(vec)):
        raise AnalysisError(f"{key}: expected a finite 3-vector (global axes) or \"x\", \"y\", "
                            f"\"z\", got {value!r}")
    norm = float(np.linalg.norm(vec))
    if norm == 0:
        raise AnalysisError(f"{key}: the zero vector has no direction; give the torque's "
                            "axis, e.g. [1, 0, 0] or \"x\" for a crankshaft along x")
    return vec / norm


def torque_roll_axis(system: System, torque_axis: ArrayLike | str,
                     body: str | None = None, *, plan: Plan | None = None) -> TorqueRollAxis:
    """The torque-roll axis of ``body`` for a torque about ``torque_axis``.

    Parameters
    ----------
    system : System
    torque_axis : (3,) array_like or {"x", "y", "z"}
        The torque's direction (global axes); its length does not matter.
    body : str, optional
        A body's name; None (the default) for the whole system as one rigid body.

    Returns
    -------
    TorqueRollAxis
        Along ``I^-1 T``, through the CoG.
    """
    plan = plan_for(system, plan)
    t = _direction(torque_axis, "torque_axis")
    name, cog, mass, _ = rigid_matrices(system, body, plan=plan)
    roll = np.asarray(np.linalg.solve(mass[3:, 3:], t), dtype=float)
    roll /= np.linalg.norm(roll)
    angle = float(np.degrees(np.arccos(np.clip(roll @ t, -1.0, 1.0))))
    up = np.array([0.0, 0.0, 1.0]) if abs(roll[2]) < np.cos(np.radians(25.0)) \
        else np.array([0.0, 1.0, 0.0])
    third = up - (up @ roll) * roll
    third /= np.linalg.norm(third)
    frame = np.column_stack([roll, np.cross(third, roll), third])
    return TorqueRollAxis(body=name, point=cog, torque=t, direction=roll, angle_deg=angle,
                          frame=frame)


def _user_frame(axes: ArrayLike) -> NDArray[np.float64]:
    """Three direction vectors, orthonormalised in order (Gram-Schmidt), as columns.

    Axis 1 keeps its direction, axis 2 is made perpendicular to it in their
    plane, axis 3 perpendicular to both on its own side.  Parallel (or zero)
    axes and a left-handed set are an :class:`~vibiso.errors.AnalysisError`.

    Parameters
    ----------
    axes : (3, 3) array_like
        Row ``i`` is axis ``i + 1`` in global coordinates (any lengths).

    Returns
    -------
    (3, 3) ndarray
        Columns: the orthonormal axes.
    """
    try:
        rows = np.asarray(axes, dtype=float)
    except (TypeError, ValueError):
        raise AnalysisError(f"frame: expected three 3-vectors (the frame's axes), got "
                            f"{axes!r}") from None
    if rows.shape != (3, 3) or not np.all(np.isfinite(rows)):
        raise AnalysisError(f"frame: expected three finite 3-vectors (the frame's axes, "
                            f"global coordinates), got shape {rows.shape}")
    out = np.zeros((3, 3))
    for i in range(3):
        length = float(np.linalg.norm(rows[i]))
        if length == 0:
            raise AnalysisError(f"frame: axis {i + 1} is the zero vector")
        rest = rows[i] - out[:, :i] @ (out[:, :i].T @ rows[i])
        if np.linalg.norm(rest) <= _PARALLEL * length:
            others = " and ".join(str(j + 1) for j in range(i))
            raise AnalysisError(f"frame: the axes are degenerate: axis {i + 1} lies in the "
                                f"span of axis {others}; give three independent directions")
        out[:, i] = rest / np.linalg.norm(rest)
    if np.linalg.det(out) < 0:
        raise AnalysisError("frame: the axes are left-handed (axis 3 points against axis 1 x "
                            "axis 2); reverse axis 3")
    return out


def frame_axes(system: System, body: str | None, frame: str | ArrayLike, *,
               torque_axis: ArrayLike | str | None = None,
               plan: Plan | None = None) -> NDArray[np.float64]:
    """The (3, 3) axes (columns) of ``frame`` for ``body``.

    Parameters
    ----------
    system : System
    body : str or None
        A body's name, or None for the whole system as one rigid body.
    frame : {"global", "principal", "tra"} or (3, 3) array_like
        A named frame, or three direction vectors, row ``i`` axis ``i + 1`` in global
        coordinates, orthonormalised in order (Gram-Schmidt): axis 1 keeps its direction,
        axis 2 is made perpendicular to it in their plane, axis 3 to both.  Parallel or
        zero axes and a left-handed set are an :class:`~vibiso.errors.AnalysisError`.
    torque_axis : (3,) array_like or {"x", "y", "z"}, optional
        The torque direction; needed by ``"tra"`` only.

    Returns
    -------
    (3, 3) ndarray
    """
    plan = plan_for(system, plan)
    if isinstance(frame, str):
        if frame == "global":
            rigid_matrices(system, body, plan=plan)  # the body must exist whatever the frame
            return np.eye(3)
        if frame == "principal":
            return principal_axes(system, body, plan=plan).axes
        if frame == "tra":
            if torque_axis is None:
                raise AnalysisError('frame "tra" needs the torque direction: give torque_axis, '
                                    'e.g. "x" or [1, 0, 0] for a crankshaft along x')
            return torque_roll_axis(system, torque_axis, body, plan=plan).frame
        choices = ", ".join(f'"{f}"' for f in FRAMES)
        raise AnalysisError(f'unknown frame "{frame}"{did_you_mean(frame, FRAMES)}; use '
                            f"{choices} or three direction vectors")
    rigid_matrices(system, body, plan=plan)
    return _user_frame(frame)
