"""The elastic centre and elastic axes of a mounting, and whether it decouples the modes.

The mounting of a body is the (6, 6) stiffness ``K`` at its CoG of the
isolators acting on it, the ground rigid and every other body held fixed (the
diagonal block of the assembled stiffness; see :func:`~.frames.rigid_matrices`),
in blocks ``[[Ktt, Ktr], [Krt, Krr]]``.  Carried to a point at ``r`` from the
CoG, the translation-rotation block becomes ``Krt - skew(r) Ktt``.  With the
lever matrix ``P = Krt Ktt^-1`` (metres):

- a force ``f`` acting through ``r`` gives a rotation ``Crr (skew(r) - P) f``
  (``Crr`` the rotational compliance), so a force along ``d`` produces pure
  translation on the line through ``d x (P d)`` along ``d`` (its *force
  line*) if and only if its *pitch* ``d . P d`` is zero;
- a torque about ``e`` produces pure rotation about the line through
  ``(P^T e) x e`` along ``e`` when ``e`` is an eigenvector of the rotational
  stiffness ``Krr - Krt Ktt^-1 Ktr`` (the *elastic axes*; the body free to
  translate) and ``e . P e`` is zero;
- an *elastic centre*, a point where every force gives pure translation and
  the stiffness splits into translation and rotation, exists exactly when
  ``P`` is skew, ``P = skew(c)``; then every force line and torque line
  passes through ``c``.  In general the point reported is the nearest,
  ``skew(c) = (P - P^T) / 2``, and the symmetric rest ``(P + P^T) / 2`` is its
  *residual*: half the distance between the force lines of the directions it
  couples.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...engine.plan import Plan, plan_for
from ...errors import AnalysisError
from ...model.geometry import block_rotation
from ...model.labels import DOF_NAMES
from .frames import aligned_eigh, frame_axes, rigid_matrices

if TYPE_CHECKING:
    from ...model.system import System

__all__ = ["ElasticCentre", "DecouplingCheck", "elastic_centre",
           "check_decoupling"]


@dataclass(frozen=True, eq=False)
class ElasticCentre:
    """The elastic centre and elastic axes of the mounting of one body (or the system).

    Attributes
    ----------
    body : str
        The body, or ``"system"`` for the whole system as one rigid body.
    cog : (3,) ndarray
        The body's CoG (m, global).
    stiffness : (6, 6) ndarray
        The mounting's stiffness at the CoG, global axes.
    point : (3,) ndarray
        The elastic centre (m, global): exact when :attr:`exact`, else the
        point nearest to one (module docstring).
    residual : (3, 3) ndarray
        ``(P + P^T) / 2`` (m): zero when the elastic centre is exact.
    exact : bool
        Whether the mounting has an elastic centre (``|residual|`` below
        ``1e-9`` of the lever matrix's size).
    translation_axes : (3, 3) ndarray
        Columns: the principal directions of the translational stiffness ``Ktt``.
    translation_stiffness : (3,) ndarray
        N/m, along them.
    force_lines : (3, 3) ndarray
        Column ``i``: the point nearest the CoG on the force line along
        translation axis ``i`` (m, global).
    force_pitch : (3,) ndarray
        ``d . P d`` (m) of each translation axis: 0 when that force line exists.
    elastic_axes : (3, 3) ndarray
        Columns: the principal directions of the rotational stiffness with the
        body free to translate, ``Krr - Krt Ktt^-1 Ktr``.
    rotation_stiffness : (3,) ndarray
        N m/rad, about them.
    torque_lines : (3, 3) ndarray
        Column ``i``: the point nearest the CoG of the axis about which a torque
        along elastic axis ``i`` rotates the body (m, global).
    torque_pitch : (3,) ndarray
        ``e . P e`` (m) of each elastic axis: 0 when that rotation is pure.
    method : str
        ``"body, others fixed"`` or ``"system as one rigid body"``.
    """

    body: str
    cog: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    point: NDArray[np.float64]
    residual: NDArray[np.float64]
    exact: bool
    translation_axes: NDArray[np.float64]
    translation_stiffness: NDArray[np.float64]
    force_lines: NDArray[np.float64]
    force_pitch: NDArray[np.float64]
    elastic_axes: NDArray[np.float64]
    rotation_stiffness: NDArray[np.float64]
    torque_lines: NDArray[np.float64]
    torque_pitch: NDArray[np.float64]
    method: str

    @property
    def offset(self) -> NDArray[np.float64]:
        """``point - cog`` (m, global)."""
        return self.point - self.cog


@dataclass(frozen=True, eq=False)
class DecouplingCheck:
    """Whether a body's mounting decouples its six rigid-body motions in a frame.

    A frame DOF ``j`` (a unit translation along, or rotation about, frame axis
    ``j`` through the CoG) moves as a mode on its own exactly when
    ``K e_j = lam_j M e_j`` with ``K`` and ``M`` at the CoG in that frame: the
    column ``(K - lam_j M) e_j`` is zero, ``lam_j = K_jj / M_jj``.  In a frame
    where ``M`` is diagonal (the principal axes) that is ``K`` diagonal, the
    elastic centre at the CoG and the elastic axes along the principal axes.  In
    the TRA frame the roll DOF ``rx`` is decoupled when the torque that its
    rotation meets is along the torque axis and it meets no force, the
    torque-roll-axis decoupling condition.

    Attributes
    ----------
    body : str
    frame : str
        ``"global"``, ``"principal"``, ``"tra"`` or ``"user"``.
    axes : (3, 3) ndarray
        The frame's axes (columns, global).
    dof_labels : tuple of str
        The frame DOFs, the rows and columns of the matrices: ``"x"`` ... ``"rz"``
        for translation along and rotation about frame axes 1, 2, 3.
    stiffness, mass : (6, 6) ndarray
        ``K`` and ``M`` at the CoG in the frame.
    coupling : (6, 6) ndarray
        ``(K_ij - lam_j M_ij) / sqrt(K_ii K_jj)`` off the diagonal, zero on it:
        column ``j`` is what a unit motion of DOF ``j`` couples into.
    decoupled_dofs : tuple of str
        The frame DOFs whose coupling column is below the tolerance.
    decoupled : bool
        All six are.
    terms : tuple of (kind, dof_i, dof_j, value)
        The coupling terms above the tolerance, largest first: ``"stiffness"``
        terms of :attr:`coupling` (a unit motion of frame DOF ``dof_j``, one of
        ``"x"`` ... ``"rz"``, meets a force or moment along ``dof_i``), then
        ``"mass"`` terms ``M_ij / sqrt(M_ii M_jj)``, ``i < j`` (products of
        inertia in the frame).
    reasons : tuple of str
        Why the layout does not decouple, in words; empty when it does.
    tolerance : float
    elastic_centre : ElasticCentre
    method : str
        ``"stiffness and mass at the CoG"``.
    """

    body: str
    frame: str
    axes: NDArray[np.float64]
    dof_labels: tuple[str, ...]
    stiffness: NDArray[np.float64]
    mass: NDArray[np.float64]
    coupling: NDArray[np.float64]
    decoupled_dofs: tuple[str, ...]
    decoupled: bool
    terms: tuple[tuple[str, str, str, float], ...]
    reasons: tuple[str, ...]
    tolerance: float
    elastic_centre: ElasticCentre
    method: str = "stiffness and mass at the CoG"


def _vector(matrix: NDArray[np.float64]) -> NDArray[np.float64]:
    """The vector ``c`` of a skew matrix ``skew(c)`` (of its skew part)."""
    return np.array([matrix[2, 1] - matrix[1, 2], matrix[0, 2] - matrix[2, 0],
                     matrix[1, 0] - matrix[0, 1]]) / 2


def elastic_centre(system: System, body: str | None = None, *,
                   plan: Plan | None = None) -> ElasticCentre:
    """The elastic centre, force lines and elastic axes of ``body``'s mounting.

    Parameters
    ----------
    system : System
    body : str, optional
        A body's name: the isolators acting on it with every other body held
        fixed.  None (the default): the whole system moving as one rigid body
        on its isolators to the ground.

    Returns
    -------
    ElasticCentre

    Raises
    ------
    AnalysisError
        When the mounting gives no stiffness along some translation (a rigid-body
        motion), which leaves the elastic centre undefined.
    """
    plan = plan_for(system, plan)
    name, cog, _, stiffness = rigid_matrices(system, body, plan=plan)
    ktt, ktr, krt, krr = stiffness[:3, :3], stiffness[:3, 3:], stiffness[3:, :3], stiffness[3:, 3:]
    kt, t_axes = aligned_eigh(ktt)
    if kt.min() <= 1e-12 * max(kt.max(), 0.0) or kt.max() <= 0:
        weak = t_axes[:, int(np.argmin(kt))]
        raise AnalysisError(f'the isolators on {name!r} give no stiffness along '
                            f"[{weak[0]:.3g}, {weak[1]:.3g}, {weak[2]:.3g}] (a rigid-body "
                            "motion), so its elastic centre is undefined")
    lever = np.asarray(np.linalg.solve(ktt.T, krt.T).T, dtype=float)  # P = Krt Ktt^-1
    centre = _vector(lever)
    residual = (lever + lever.T) / 2
    rotational = krr - lever @ ktr
    kr, r_axes = aligned_eigh(rotational)
    size = max(float(np.abs(lever).max()), float(np.sqrt(np.abs(kr).max() / kt.max())))
    force_lines = np.column_stack([cog + np.cross(d, lever @ d) for d in t_axes.T])
    torque_lines = np.column_stack([cog + np.cross(lever.T @ e, e) for e in r_axes.T])
    return ElasticCentre(
        body=name, cog=cog, stiffness=stiffness, point=cog + centre, residual=residual,
        exact=bool(np.abs(residual).max() <= 1e-9 * size), translation_axes=t_axes,
        translation_stiffness=kt, force_lines=force_lines,
        force_pitch=np.einsum("ik,ij,jk->k", t_axes, lever, t_axes), elastic_axes=r_axes,
        rotation_stiffness=kr, torque_lines=torque_lines,
        torque_pitch=np.einsum("ik,ij,jk->k", r_axes, lever, r_axes),
        method="system as one rigid body" if body is None else "body, others fixed")


def _normalised(matrix: NDArray[np.float64], scale: NDArray[np.float64]) -> NDArray[np.float64]:
    """``matrix_ij / sqrt(scale_i scale_j)``, zero where the scale is zero."""
    root = np.sqrt(np.clip(scale, 0.0, None))
    denom = np.outer(root, root)
    return np.divide(matrix, denom, out=np.zeros_like(matrix), where=denom > 0)


def _coupling(k: NDArray[np.float64], m: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(K_ij - lam_j M_ij) / sqrt(K_ii K_jj)`` off the diagonal, ``lam_j = K_jj / M_jj``.

    A DOF ``i`` without stiffness (``K_ii = 0``; then ``K_ij = 0``, K being positive
    semi-definite) is scaled by ``lam_j M_ii`` instead, so that its inertial coupling
    still shows; a DOF ``j`` without stiffness has ``lam_j = 0`` and couples into nothing.
    """
    lam = np.diag(k) / np.diag(m)
    residual = k - m * lam[None, :]
    row = np.where(np.diag(k)[:, None] > 0, np.diag(k)[:, None], lam[None, :] * np.diag(m)[:, None])
    denom = np.sqrt(np.clip(row * np.diag(k)[None, :], 0.0, None))
    out = np.divide(residual, denom, out=np.zeros_like(residual), where=denom > 0)
    np.fill_diagonal(out, 0.0)
    return out


def _angle_deg(a: NDArray[np.float64], b: NDArray[np.float64]) -> float:
    """Largest angle between matching columns (axes, sign ignored)."""
    cosines = np.abs(np.einsum("ij,ij->j", a, b))
    return float(np.degrees(np.arccos(np.clip(cosines.min(), -1.0, 1.0))))


def check_decoupling(system: System, body: str | None = None, *,
                     frame: str | ArrayLike = "principal",
                     torque_axis: ArrayLike | str | None = None,
                     tolerance: float = 1e-6, plan: Plan | None = None) -> DecouplingCheck:
    """Whether the mounting of ``body`` decouples its rigid-body modes in ``frame``, and why not.

    Parameters
    ----------
    system : System
    body : str, optional
        A body (the others held fixed), or None for the whole system as one
        rigid body.
    frame : {"principal", "global", "tra"} or (3, 3) array_like
        The frame whose DOFs should be the modes (see
        :func:`~.frames.frame_axes`); default the principal axes of inertia.
    torque_axis : (3,) array_like or {"x", "y", "z"}, optional
        The torque direction, for ``frame="tra"``.
    tolerance : float
        The largest relative coupling term counted as zero, > 0.

    Returns
    -------
    DecouplingCheck
    """
    plan = plan_for(system, plan)
    if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)) \
            or not 0 < tolerance < 1:
        raise AnalysisError(f"tolerance must be a number between 0 and 1, got {tolerance!r}")
    centre = elastic_centre(system, body, plan=plan)
    name, _, mass, stiffness = rigid_matrices(system, body, plan=plan)
    axes = frame_axes(system, body, frame, torque_axis=torque_axis, plan=plan)
    turn = block_rotation(axes)
    k_f, m_f = turn.T @ stiffness @ turn, turn.T @ mass @ turn
    coupling = _coupling(k_f, m_f)
    inertial = _normalised(m_f, np.diag(m_f))
    np.fill_diagonal(inertial, 0.0)
    bad = np.abs(coupling) > tolerance
    decoupled = tuple(DOF_NAMES[j] for j in range(6) if not bad[:, j].any())
    terms = [("stiffness", DOF_NAMES[i], DOF_NAMES[j], float(coupling[i, j]))
             for i in range(6) for j in range(6) if bad[i, j]]
    terms.sort(key=lambda t: -abs(t[3]))
    masses = [("mass", DOF_NAMES[i], DOF_NAMES[j], float(inertial[i, j]))
              for i in range(6) for j in range(i + 1, 6) if abs(inertial[i, j]) > tolerance]
    masses.sort(key=lambda t: -abs(t[3]))
    reasons = _reasons(centre, axes, bad, masses, tolerance)
    return DecouplingCheck(body=name, frame=frame if isinstance(frame, str) else "user",
                           axes=axes, dof_labels=tuple(DOF_NAMES), stiffness=k_f, mass=m_f,
                           coupling=coupling, decoupled_dofs=decoupled,
                           decoupled=len(decoupled) == 6,
                           terms=(*terms, *masses), reasons=reasons, tolerance=float(tolerance),
                           elastic_centre=centre)


def _reasons(centre: ElasticCentre, axes: NDArray[np.float64], bad: NDArray[np.bool_],
             masses: list[tuple[str, str, str, float]], tolerance: float) -> tuple[str, ...]:
    out = []
    if bad[:3, 3:].any() or bad[3:, :3].any():
        distance = float(np.linalg.norm(centre.offset))
        where = "its elastic centre" if centre.exact else "the nearest point to an elastic " \
            f"centre (none exists: residual {np.abs(centre.residual).max():.3g} m)"
        pairs = ", ".join(f"{DOF_NAMES[i]}-{DOF_NAMES[j]}" for i in range(3)
                          for j in range(3, 6) if bad[i, j] or bad[j, i])
        out.append(f"translation and rotation are coupled ({pairs}): {where} is "
                   f"{distance:.4g} m from the CoG, offset "
                   f"[{', '.join(f'{v:.4g}' for v in centre.offset)}] m")
    if bad[:3, :3].any():
        out.append("the translational stiffness axes are not along the frame axes (up to "
                   f"{_angle_deg(centre.translation_axes, axes):.3g} deg apart)")
    if bad[3:, 3:].any():
        out.append("the elastic axes are not along the frame axes (up to "
                   f"{_angle_deg(centre.elastic_axes, axes):.3g} deg apart)")
    if masses:
        out.append("the mass is coupled in this frame (products of inertia "
                   + ", ".join(f"{t[1]}-{t[2]}" for t in masses)
                   + f" above {tolerance:g}); the principal axes have none")
    return tuple(out)
