"""The model's value types: rigid bodies, isolators and the system they form.

All are frozen dataclasses, validated and coerced on construction; a changed
copy is ``dataclasses.replace(obj, ...)``.  Units are SI throughout.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ModelError, did_you_mean
from . import coerce
from .cases import Forcing, LoadCase
from .foundation import Foundation
from .geometry import block_rotation, compose_rotations, point_transfer
from .labels import DOF_NAMES, GROUND, LOAD_NAMES
from .points import Point
from .shock import ShockCase
from .units import GRAVITY, angular

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence

    from .frequency_table import FrequencyTable

__all__ = ["GROUND", "DOF_NAMES", "LOAD_NAMES", "DEFAULT_AXES", "FORMULATIONS", "RigidBody",
           "Isolator", "System", "isolator_axes", "check_references"]

#: An isolator's formulations: the paper's, and a bushing acting at an elastic centre.
FORMULATIONS = ("paper", "bushing")
#: Unrotated isolator axes, columns p, q, r: p = global z, q = global x, r = global y.
DEFAULT_AXES = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])


def _check_name(name: object, what: str) -> str:
    if not isinstance(name, str) or not name.strip():
        raise ModelError(f"{what} name must be a non-empty string, got {name!r}", key="name")
    if name == GROUND:
        raise ModelError(f'"{GROUND}" is reserved for the rigid foundation', key="name")
    return name


@dataclass(frozen=True, eq=False)
class RigidBody:
    """A rigid body with six DOF: CoG translations x, y, z and rotations rx, ry, rz.

    Parameters
    ----------
    name : str
        Unique in the system; ``"ground"`` is reserved.
    mass : float
        kg, > 0.
    inertia : (3,) or (6,) or (3, 3) array_like
        About the CoG, along the global axes (kg m^2): ``[Ixx, Iyy, Izz]``,
        ``[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` with ``Ixy = integral of x*y dm``, or
        the tensor.  Stored as the (3, 3) tensor.
    cog : (3,) array_like
        Global position of the CoG (m).
    intermediate_of : str, optional
        The isolator this body is the intermediate mass of, if any.
    """

    name: str
    mass: float
    inertia: NDArray[np.float64]
    cog: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    intermediate_of: str | None = None

    if TYPE_CHECKING:
        # What the constructor accepts; __post_init__ coerces to the stored types above.
        def __init__(self, name: str, mass: float, inertia: ArrayLike, cog: ArrayLike = ...,
                     intermediate_of: str | None = None) -> None: ...

    def __post_init__(self) -> None:
        try:
            _check_name(self.name, "a body")
            object.__setattr__(self, "mass", coerce.as_scalar(self.mass, "mass", minimum=0.0,
                                                               strict=True))
            object.__setattr__(self, "inertia", coerce.as_inertia(self.inertia))
            object.__setattr__(self, "cog", coerce.as_vector(self.cog, "cog"))
        except ModelError as err:
            raise err.located(element=f'body "{self.name}"') from None

    @property
    def mass_matrix(self) -> NDArray[np.float64]:
        """(6, 6) mass matrix about the CoG: ``blockdiag(m I, inertia)``."""
        out = np.zeros((6, 6))
        out[:3, :3] = self.mass * np.eye(3)
        out[3:, 3:] = self.inertia
        return out


def isolator_axes(
    *,
    rotations_deg: Sequence[tuple[str, float]] | None = None,
    axes: Mapping[str, ArrayLike] | None = None,
    matrix: ArrayLike | None = None,
) -> NDArray[np.float64]:
    """An isolator's local axes (columns p, q, r) from one way of giving them.

    Parameters
    ----------
    rotations_deg : list of (axis, angle_deg), optional
        Successive rotations about the fixed global axes, applied in order to
        the unrotated frame (p = z, q = x, r = y).
    axes : {"p": (3,), "q": (3,)}, optional
        Directions of p and q (any length, perpendicular); r = p x q.
    matrix : (3, 3) array_like, optional
        Columns p, q, r in global coordinates; orthonormal and right-handed.

    Exactly one must be given (none gives the unrotated frame).
    """
    given = [k for k, v in (("rotations_deg", rotations_deg), ("axes", axes),
                            ("matrix", matrix)) if v is not None]
    if len(given) > 1:
        raise ModelError(f"give exactly one of rotations_deg, axes, matrix; got {', '.join(given)}",
                         key="orientation")
    if rotations_deg is not None:
        steps = []
        for n, step in enumerate(rotations_deg):
            key = f"orientation.rotations_deg[{n}]"
            if not isinstance(step, (list, tuple)) or len(step) != 2:
                raise ModelError(f'expected ["x"|"y"|"z", angle_deg], got {step!r}', key=key)
            if step[0] not in ("x", "y", "z"):
                raise ModelError(f'unknown axis "{step[0]}"; the axis is "x", "y" or "z"',
                                 key=key)
            steps.append((step[0], coerce.as_scalar(step[1], key)))
        return compose_rotations(steps) @ DEFAULT_AXES
    if axes is not None:
        if set(axes) != {"p", "q"}:
            raise ModelError(f"expected the keys p and q, got {', '.join(sorted(axes)) or 'none'}",
                             key="orientation.axes")
        p = coerce.as_vector(axes["p"], "orientation.axes.p")
        q = coerce.as_vector(axes["q"], "orientation.axes.q")
        for name, vec in (("p", p), ("q", q)):
            if np.linalg.norm(vec) == 0:
                raise ModelError("must not be the zero vector", key=f"orientation.axes.{name}")
        p, q = p / np.linalg.norm(p), q / np.linalg.norm(q)
        if abs(p @ q) > 1e-6:
            angle = np.degrees(np.arccos(np.clip(p @ q, -1, 1)))
            raise ModelError(f"p and q must be perpendicular; they are {angle:.4g} deg apart",
                             key="orientation.axes")
        return np.column_stack([p, q, np.cross(p, q)])
    if matrix is not None:
        return coerce.as_axes(matrix, "orientation.matrix")
    return DEFAULT_AXES.copy()


@dataclass(frozen=True, eq=False)
class Isolator:
    """One resilient element joining two bodies, or a body and the ground.

    With ``formulation="paper"`` (the default) its deflection is the motion
    of ``body_a`` at ``point_a`` minus that of ``body_b`` at ``point_b`` (zero
    for the ground), each point moving with its own body (the paper's eqs.
    39-54, also when the points differ), and its forces act at those points.
    When the points differ, a rigid motion of the two bodies together then
    strains it and its forces on the two bodies are not in moment balance.
    With ``formulation="bushing"`` the stiffness acts at ``elastic_centre``,
    carried rigidly to both bodies: the deflection is the motion of
    ``body_a`` minus that of ``body_b``, both at the elastic centre, so a rigid
    motion of the two together produces no force, and its equal and opposite
    forces act there (transmitted forces and static loads are reported at
    the elastic centre).  The two agree when ``point_a``, ``point_b`` and
    the elastic centre coincide.  See :attr:`force_points`.

    Parameters
    ----------
    name : str
    body_a : str
        Name of a body.
    point_a : (3,) array_like
        Global position of the attachment on ``body_a`` (m).
    body_b : str
        Name of a body, or ``"ground"`` (default).
    point_b : (3,) array_like, optional
        Global position of the attachment on ``body_b``; default ``point_a``.
    stiffness : (6,) or (6, 6) array_like
        Local stiffness along p, q, r (N/m) then about p, q, r (N m/rad).
    axes : (3, 3) array_like
        Local axes, columns p, q, r in global coordinates
        (see :func:`isolator_axes`); default p = z, q = x, r = y.
    loss_factor : float
        Structural damping: the stiffness becomes ``K (1 + i eta)``.
    damping : (6,) or (6, 6) array_like
        Viscous damping in the same local axes (N s/m, N m s/rad).
    rated_load : float, optional
        The largest axial (p) compression the isolator is rated for (N).
    max_deflection : float, optional
        The largest translational deflection allowed (m).
    table : FrequencyTable, optional
        Dynamic stiffness ratio and loss factor against frequency
        (:mod:`vibiso.model.frequency_table`); it replaces ``loss_factor`` in the
        frequency response.  Static and modal analyses use ``stiffness``.
    formulation : {"paper", "bushing"}
        Where the deflection is measured and the forces act (above).
    elastic_centre : (3,) array_like, optional
        Global position of a bushing's elastic centre (m); None (the
        default) is the midpoint of ``point_a`` and ``point_b``.  Only with
        ``formulation="bushing"``.
    max_shock_deflection : float or (3,) array_like, optional
        The snubber or rattle-space clearance under shock (m): one value for
        the magnitude of the translational deflection, or three for p, q, r.
        A shock analysis flags an isolator that deflects further.
    """

    name: str
    body_a: str
    point_a: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    body_b: str = GROUND
    # None (the default) means point_a: __post_init__ always stores an array, which
    # the checker cannot know from the default.
    point_b: NDArray[np.float64] = None  # type: ignore[assignment]
    axes: NDArray[np.float64] = field(default_factory=lambda: DEFAULT_AXES.copy())
    loss_factor: float = 0.0
    damping: NDArray[np.float64] = field(default_factory=lambda: np.zeros(6))
    rated_load: float | None = None
    max_deflection: float | None = None
    table: FrequencyTable | None = None
    formulation: str = "paper"
    elastic_centre: NDArray[np.float64] | None = None
    max_shock_deflection: float | NDArray[np.float64] | None = None

    if TYPE_CHECKING:
        # What the constructor accepts; __post_init__ coerces to the stored types above.
        def __init__(self, name: str, body_a: str, point_a: ArrayLike, stiffness: ArrayLike,
                     body_b: str = GROUND, point_b: ArrayLike | None = None,
                     axes: ArrayLike = ..., loss_factor: float = 0.0, damping: ArrayLike = ...,
                     rated_load: float | None = None, max_deflection: float | None = None,
                     table: FrequencyTable | None = None, formulation: str = "paper",
                     elastic_centre: ArrayLike | None = None,
                     max_shock_deflection: ArrayLike | None = None) -> None: ...

    def __post_init__(self) -> None:
        from .frequency_table import FrequencyTable

        try:
            _check_name(self.name, "an isolator")
            if self.table is not None and not isinstance(self.table, FrequencyTable):
                raise ModelError(f"expected a FrequencyTable, got {type(self.table).__name__}",
                                 key="frequency_table")
            for key in ("rated_load", "max_deflection"):
                if getattr(self, key) is not None:
                    object.__setattr__(self, key, coerce.as_scalar(
                        getattr(self, key), key, minimum=0.0, strict=True))
            for key in ("body_a", "body_b"):
                value = getattr(self, key)
                if not isinstance(value, str) or not value:
                    raise ModelError(f"expected a body name, got {value!r}", key=key)
            if self.body_a == GROUND:
                raise ModelError('must be a body; the ground goes on body_b', key="body_a")
            if self.body_a == self.body_b:
                raise ModelError(f'joins body "{self.body_a}" to itself', key="body_b")
            point_a = coerce.as_vector(self.point_a, "point_a")
            point_b = point_a if self.point_b is None else coerce.as_vector(self.point_b,
                                                                            "point_b")
            object.__setattr__(self, "point_a", point_a)
            object.__setattr__(self, "point_b", point_b.copy())
            object.__setattr__(self, "elastic_centre", self._checked_centre())
            object.__setattr__(self, "stiffness",
                               coerce.as_six_by_six(self.stiffness, "stiffness", "stiffness"))
            object.__setattr__(self, "damping",
                               coerce.as_six_by_six(self.damping, "damping", "damping"))
            object.__setattr__(self, "axes", coerce.as_axes(self.axes, "orientation"))
            object.__setattr__(self, "loss_factor",
                               coerce.as_scalar(self.loss_factor, "loss_factor", minimum=0.0))
            if self.max_shock_deflection is not None:
                from .points import check_clearance

                object.__setattr__(self, "max_shock_deflection", check_clearance(
                    self.max_shock_deflection, "max_shock_deflection"))
        except ModelError as err:
            raise err.located(element=f'isolator "{self.name}"') from None

    def _checked_centre(self) -> NDArray[np.float64] | None:
        if not isinstance(self.formulation, str) or self.formulation not in FORMULATIONS:
            given = (f'"{self.formulation}"{did_you_mean(self.formulation, FORMULATIONS)}'
                     if isinstance(self.formulation, str) else repr(self.formulation))
            choices = " or ".join(f'"{name}"' for name in FORMULATIONS)
            raise ModelError(f"unknown formulation {given}; use {choices}", key="formulation")
        if self.formulation == "paper":
            if self.elastic_centre is not None:
                raise ModelError('an elastic centre goes with formulation = "bushing"; the '
                                 "paper's formulation acts at point_a and point_b",
                                 key="elastic_centre")
        # None stays None (the midpoint, found when needed), so that a replaced
        # copy with moved points or the other formulation stays consistent.
        if self.elastic_centre is None:
            return None
        return coerce.as_vector(self.elastic_centre, "elastic_centre")

    @property
    def force_points(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(on_a, on_b)``: where the deflection is measured and the forces act.

        ``(point_a, point_b)`` for the paper's formulation, the elastic centre
        twice for a bushing (``elastic_centre``, or the midpoint of
        ``point_a`` and ``point_b``).  :func:`vibiso.engine.elements.element_maps`
        evaluates each body's motion at its point; transmitted forces and the
        static ground reaction are reported at ``on_b``.
        """
        if self.formulation == "paper":
            return self.point_a, self.point_b
        centre = (self.point_a + self.point_b) / 2 if self.elastic_centre is None \
            else self.elastic_centre
        return centre, centre

    @property
    def grounded(self) -> bool:
        """True when the isolator's ``body_b`` is the foundation."""
        return self.body_b == GROUND


@dataclass(frozen=True, eq=False)
class System:
    """Rigid bodies joined to each other and to a rigid foundation by isolators.

    Parameters
    ----------
    bodies : sequence of RigidBody
        In DOF order: each contributes ``[x, y, z, rx, ry, rz]``.
    isolators : sequence of Isolator
    name : str
    gravity : (3,) array_like
        m/s^2, for the static analysis; default ``[0, 0, -9.81]``
        (:data:`vibiso.model.units.GRAVITY`).
    load_cases : sequence of LoadCase
        Extra quasi-static load cases (:mod:`vibiso.model.cases`; solved by
        :mod:`vibiso.analysis.static`).
    forcing : sequence of Forcing
        The machine's forcing frequencies (:mod:`vibiso.model.cases`; checked by
        :mod:`vibiso.analysis.forcing`).
    points : sequence of Point
        Named points on the bodies, with their sway space (:mod:`vibiso.model.points`).
    shock : sequence of ShockCase
        The foundation shocks to analyse (:mod:`vibiso.model.shock`; run by
        :mod:`vibiso.analysis.shock`).
    foundation : Foundation, optional
        The flexible foundation the mounts stand on, as the model file's
        ``[foundation]`` defines it (:mod:`vibiso.model.foundation`); the
        analyses of the System alone treat the foundation as rigid, and the
        foundation analyses take it from here or as an argument.
    """

    bodies: tuple[RigidBody, ...]
    isolators: tuple[Isolator, ...]
    name: str = ""
    gravity: NDArray[np.float64] = field(default_factory=lambda: np.array([0.0, 0.0, -GRAVITY]))
    load_cases: tuple[LoadCase, ...] = ()
    forcing: tuple[Forcing, ...] = ()
    points: tuple[Point, ...] = ()
    shock: tuple[ShockCase, ...] = ()
    foundation: Foundation | None = None
    #: ``"<body>.<dof>"`` for every DOF, in matrix order.
    dof_labels: tuple[str, ...] = field(init=False, repr=False)
    #: Position of each body in :attr:`bodies` by name.
    body_index: dict[str, int] = field(init=False, repr=False)

    if TYPE_CHECKING:
        # What the constructor accepts; __post_init__ makes the sequences tuples.
        def __init__(self, bodies: Sequence[RigidBody], isolators: Sequence[Isolator],
                     name: str = "", gravity: ArrayLike = ...,
                     load_cases: Sequence[LoadCase] = (), forcing: Sequence[Forcing] = (),
                     points: tuple[Point, ...] = (), shock: tuple[ShockCase, ...] = (),
                     foundation: Foundation | None = None) -> None: ...

    def __post_init__(self) -> None:
        object.__setattr__(self, "bodies", tuple(self.bodies))
        object.__setattr__(self, "isolators", tuple(self.isolators))
        object.__setattr__(self, "load_cases", tuple(self.load_cases))
        object.__setattr__(self, "forcing", tuple(self.forcing))
        object.__setattr__(self, "gravity", coerce.as_vector(self.gravity, "gravity"))
        _check_kind(self.load_cases, LoadCase, "load_cases")
        _check_kind(self.forcing, Forcing, "forcing")
        if not self.bodies:
            raise ModelError("a system needs at least one body", key="bodies")
        _unique([b.name for b in self.bodies], "bodies", "body")
        _unique([i.name for i in self.isolators], "isolators", "isolator")
        check_references([b.name for b in self.bodies], self.isolators)
        if self.points or self.shock:
            _check_shock_values(self)
        if self.foundation is not None:
            _check_kind((self.foundation,), Foundation, "foundation")
        # Set once here, with the fields: nothing is added to a System after construction.
        object.__setattr__(self, "dof_labels",
                           tuple(f"{b.name}.{d}" for b in self.bodies for d in DOF_NAMES))
        object.__setattr__(self, "body_index", {b.name: n for n, b in enumerate(self.bodies)})
        with np.errstate(over="ignore", invalid="ignore"):
            _check_scale(self)

    @property
    def ndof(self) -> int:
        return 6 * len(self.bodies)

    def body(self, name: str) -> RigidBody:
        """The body called ``name``."""
        return self.bodies[self.body_index[name]]

    @property
    def total_mass(self) -> float:
        return float(sum(b.mass for b in self.bodies))


class _Joint(Protocol):
    """What :func:`check_references` reads of an isolator or a model file's entry."""

    @property
    def name(self) -> str: ...


def check_references(bodies: Sequence[str], isolators: Sequence[_Joint]) -> None:
    """Every isolator's ``body_a`` and ``body_b`` names a body or the ground.

    ``isolators`` are anything with ``name``, ``body_a`` and ``body_b`` (the
    model file checks its own entries, so that the index is the file's).
    """
    known = set(bodies)
    for n, iso in enumerate(isolators):
        for key in ("body_a", "body_b"):
            target = getattr(iso, key)
            if target != GROUND and target not in known:
                raise ModelError(
                    f'unknown body "{target}"{did_you_mean(target, [*bodies, GROUND])}; '
                    f"bodies are: {', '.join(bodies)}, or {GROUND}",
                    element=f'isolators[{n}] "{iso.name}"', key=key)


def _check_scale(system: System) -> None:
    """Refuse finite inputs whose products would overflow, before anything is computed.

    Each number is below :data:`~vibiso.model.coerce.LARGEST` already; here the
    quantities the analyses build from them must be too: each body's inertia
    about the origin and weight, each isolator's stiffness, structural and
    viscous damping carried to the bodies' CoGs (and summed on each body), and
    each forcing's inertia force, so that no inf or nan reaches a solver.
    """
    if not _within_scale(system):
        _check_each_scale(system)
    check = coerce.check_magnitude
    for n, forcing in enumerate(system.forcing):
        try:
            if not any(forcing.excitation.values()):
                zero = "amplitude 0" if forcing.amplitude == 0 else "every amplitude 0"
                raise ModelError(f"the load is zero ({zero}), so nothing is transmitted and "
                                 "its isolation is undefined; give a non-zero amplitude (N or "
                                 "N m), or remove the entry",
                                 key="amplitude" if forcing.amplitude == 0 else "input")
            check_inertia_force(system, forcing.frequency_hz)
            for label, value in forcing.excitation.items():
                check(abs(value), f"the load {label} x amplitude", "amplitude")
        except ModelError as err:
            raise err.located(element=f'forcing[{n}] "{forcing.name}"') from None


def check_inertia_force(system: System, frequency_hz: float, key: str = "frequency_hz") -> None:
    """Refuse a frequency whose inertia force (2 pi f)^2 x the largest mass or inertia
    of any body would overflow a solve (a ModelError at ``key``)."""
    coerce.check_magnitude(float(angular(frequency_hz) ** 2 * largest_inertia(system)),
                           "the inertia force (2 pi frequency_hz)^2 x the largest mass or "
                           "inertia", key)


def largest_inertia(system: System) -> float:
    """The largest mass or inertia entry of any body, which (2 pi f)^2 multiplies."""
    return max(max(body.mass, float(np.abs(body.inertia).max())) for body in system.bodies)


#: What :func:`_within_scale` allows: far enough below :data:`~vibiso.model.coerce.LARGEST`
#: that the rounding of its batched products cannot decide a check.
_SAFE = coerce.LARGEST / 2


def _within_scale(system: System) -> bool:
    """Whether every quantity :func:`_check_scale` checks on the bodies, load cases and
    isolators is certainly below the limit: the same products, for all of them at once.

    False sends the check to :func:`_check_each_scale`, one element at a time, which
    finds the first one too large, with its message (or passes one close to the limit).
    """
    bodies = system.bodies
    mass = np.array([body.mass for body in bodies])
    cog = np.array([body.cog for body in bodies])
    g = float(np.linalg.norm(system.gravity))
    if not (np.all(mass * (cog * cog).sum(axis=1) <= _SAFE) and np.all(mass * g <= _SAFE)):
        return False
    heaviest = mass.max()
    if not all(heaviest * float(np.linalg.norm(case.acceleration)) <= _SAFE
               for case in system.load_cases):
        return False
    isolators = system.isolators
    if not isolators:
        return True
    n = len(isolators)
    index = {body.name: n for n, body in enumerate(bodies)}
    tables = [iso.table for iso in isolators]
    ratio = np.array([1.0 if t is None else float(np.max(t.ratio)) for t in tables])
    table_loss = np.array([0.0 if t is None else float(np.max(t.loss_factor)) for t in tables])
    loss = np.array([iso.loss_factor for iso in isolators])
    stiffness = np.array([iso.stiffness for iso in isolators])
    damping = np.array([iso.damping for iso in isolators])
    points = np.array([iso.force_points for iso in isolators])  # (n, 2, 3)
    # First a bound, without the products: a column of local = to_local @ transfer has
    # an absolute sum of at most sqrt(6) (1 + 2 |arm|max), so every entry of
    # local^T X local is at most 6 (1 + 2 |arm|max)^2 |X|max, and a body's sum at most
    # that summed over its isolators; |arm| <= |point| + |cog|.
    arm = np.abs(points).max() + np.abs(cog).max()
    each = np.maximum(np.abs(stiffness).max(axis=(1, 2)), np.abs(damping).max(axis=(1, 2))) \
        * np.maximum(ratio, 1.0) * (1 + table_loss) * np.maximum(loss, 1.0)
    if 6 * (1 + 2 * arm) ** 2 * each.sum() <= _SAFE:
        return True
    to_local = np.zeros((n, 6, 6))
    axes_t = np.array([iso.axes for iso in isolators]).transpose(0, 2, 1)
    to_local[:, :3, :3] = to_local[:, 3:, 3:] = axes_t
    summed = np.zeros(len(bodies))
    for side, names in enumerate(([iso.body_a for iso in isolators],
                                  [iso.body_b for iso in isolators])):
        which = np.array([index.get(name, -1) for name in names])
        on = which >= 0
        if not on.any():
            continue
        arm = points[on, side] - cog[which[on]]
        # local = to_local @ point_transfer(arm): [[A^T, A^T skew(arm)^T], [0, A^T]]
        transfer = np.broadcast_to(np.eye(6), (len(arm), 6, 6)).copy()
        x, y, z = arm.T
        transfer[:, 0, 4], transfer[:, 0, 5] = z, -y
        transfer[:, 1, 3], transfer[:, 1, 5] = -z, x
        transfer[:, 2, 3], transfer[:, 2, 4] = y, -x
        local = to_local[on] @ transfer
        local_t = local.transpose(0, 2, 1)
        carried = np.abs(local_t @ stiffness[on] @ local).max(axis=(1, 2))
        viscous = np.abs(local_t @ damping[on] @ local).max(axis=(1, 2))
        tabled = carried * ratio[on] * (1 + table_loss[on])
        if not (np.all(carried <= _SAFE) and np.all(carried * loss[on] <= _SAFE)
                and np.all(tabled <= _SAFE) and np.all(viscous <= _SAFE)):
            return False
        summed += np.bincount(which[on], weights=carried * np.maximum(ratio[on], 1.0),
                              minlength=len(bodies))
    return bool(np.all(summed <= _SAFE))


def _check_each_scale(system: System) -> None:
    """The checks of :func:`_check_scale` on the bodies, load cases and isolators, one
    at a time in the model's order: the first quantity too large raises."""
    check = coerce.check_magnitude
    index = {body.name: n for n, body in enumerate(system.bodies)}
    g = float(np.linalg.norm(system.gravity))
    for body in system.bodies:
        try:
            check(body.mass * float(body.cog @ body.cog),
                  "the inertia about the origin, mass x |cog|^2,", "cog")
            check(body.mass * g, f"the weight, mass x |gravity| ({g:g} m/s^2),", "mass")
        except ModelError as err:
            raise err.located(element=f'body "{body.name}"') from None
    for n, case in enumerate(system.load_cases):
        accel = float(np.linalg.norm(case.acceleration))
        heaviest = max(body.mass for body in system.bodies)
        try:
            check(heaviest * accel, "the largest body's mass x |acceleration|", "acceleration")
        except ModelError as err:
            raise err.located(element=f'load_cases[{n}] "{case.name}"') from None
    summed = np.zeros(len(system.bodies))
    for iso in system.isolators:
        ratio = 1.0 if iso.table is None else float(np.max(iso.table.ratio))
        table_loss = 0.0 if iso.table is None else float(np.max(iso.table.loss_factor))
        on_a, on_b = iso.force_points
        to_local = block_rotation(iso.axes).T
        try:
            for body_name, point in ((iso.body_a, on_a), (iso.body_b, on_b)):
                if body_name not in index:
                    continue
                body = system.bodies[index[body_name]]
                local = to_local @ point_transfer(point - body.cog)
                arm = float(np.linalg.norm(point - body.cog))
                where = f'carried to the CoG of "{body.name}" (lever arm {arm:g} m)'
                stiffness = np.abs(local.T @ iso.stiffness @ local).max()
                check(stiffness, f"the stiffness {where}", "stiffness")
                check(stiffness * iso.loss_factor, f"loss_factor x the stiffness {where}",
                      "loss_factor")
                check(stiffness * ratio * (1 + table_loss), "the table's largest stiffness "
                      f"ratio x (1 + its largest loss factor) x the stiffness {where}",
                      "frequency_table")
                check(np.abs(local.T @ iso.damping @ local).max(), f"the damping {where}",
                      "damping")
                summed[index[body_name]] += stiffness * max(ratio, 1.0)
                check(summed[index[body_name]], f'the stiffness of the isolators on '
                      f'"{body.name}", summed up to this one,', "stiffness")
        except ModelError as err:
            raise err.located(element=f'isolator "{iso.name}"') from None


def _check_kind(items: tuple[object, ...], kind: type, key: str) -> None:
    for n, item in enumerate(items):
        if not isinstance(item, kind):
            raise ModelError(f"expected a {kind.__name__}, got {type(item).__name__}",
                             key=f"{key}[{n}]")


def _unique(names: list[str], key: str, what: str) -> None:
    seen: dict[str, int] = {}
    for n, name in enumerate(names):
        if name in seen:
            raise ModelError(f'duplicate {what} name "{name}" (also {key}[{seen[name]}])',
                             element=f'{key}[{n}] "{name}"', key="name")
        seen[name] = n


def _check_shock_values(system: System) -> None:
    """The named points and shock cases: their types, unique names, known bodies."""
    object.__setattr__(system, "points", tuple(system.points))
    object.__setattr__(system, "shock", tuple(system.shock))
    _check_kind(system.points, Point, "points")
    _check_kind(system.shock, ShockCase, "shock")
    _unique([p.name for p in system.points], "points", "point")
    _unique([c.name for c in system.shock], "shock", "shock case")
    bodies = [b.name for b in system.bodies]
    for n, point in enumerate(system.points):
        if point.body not in bodies:
            raise ModelError(f'unknown body "{point.body}"{did_you_mean(point.body, bodies)}; '
                             f"bodies are: {', '.join(bodies)}",
                             element=f'points[{n}] "{point.name}"', key="body")
