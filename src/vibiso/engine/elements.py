"""The element layer: how an isolator is deflected, how stiff it is, what force it gives.

Every analysis reaches an isolator through this module:

- :func:`element_maps`: the map ``G`` from the DOFs of the bodies each isolator
  joins to its local deflection, batched (:func:`element_map`: one isolator's);
  :func:`ground_map`: the same rule for the ground's motion at ``point_b``.
- :func:`complex_stiffness`: the one formula ``K (1 + i eta sign(w)) + i w C``
  (written for any stiffness, loss and damping matrices, local or assembled);
  :func:`mount_types` and :func:`type_stiffness`: the element's dynamic
  stiffness ``K*(w) + i w C`` evaluated once per *mount type* (isolators
  with equal stiffness, damping, loss factor and table share it); a
  frequency table is interpolated once per table and analysis.
- :func:`deflection_map`: ``(6 nisolators, ndof)`` sparse map of every
  isolator's local deflection, and :func:`isolator_forces`: ``-Z_e(w) d``
  batched over isolators and frequencies (one matrix product per mount type);
  :func:`ground_forces`: the one path from grounded isolators' forces to the
  foundation's, and :func:`ground_force_map`: those forces observed directly
  in the solve where the element is linear in fixed real maps.

Sign convention, static and dynamic (static
:class:`~vibiso.analysis.static.IsolatorLoads`, dynamic
:class:`~vibiso.analysis.excitation.LoadResponse`): an isolator's
*deflection* is ``d = u_a - u_b``, its body_a side's motion minus its body_b
side's (the ground's for a grounded isolator), in local axes; its *force*
is the force it applies **to body_a**, the supported side, ``-Z_e d`` (a
spring resists its deflection).  The force on body_b is the opposite, and
for a grounded isolator that is the force on the foundation
(``transmitted``, in global axes).

At 0 Hz hysteretic damping gives no force (``sign(0) = 0``): the static
stiffness alone, and a frequency table gives its ratio 1.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np
import scipy.sparse
from numpy.typing import NDArray

from ..errors import FrequencyTableWarning
from ..model.frequency_table import complex_scaling
from ..model.geometry import block_rotation, point_transfer, skew
from ..model.units import hertz

if TYPE_CHECKING:
    from ..model.frequency_table import FrequencyTable
    from ..model.system import Isolator, System

__all__ = ["ElementMap", "MountTypes", "element_map", "element_maps",
           "element_points", "ground_map",
           "complex_stiffness", "element_stiffness", "element_dynamic_stiffness",
           "mount_types", "type_stiffness", "deflection_map", "isolator_forces",
           "warn_outside_tables", "GroundForceMap", "ground_force_map", "ground_forces",
           "positions", "element_rows"]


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


def element_map(system: System, isolator: Isolator | int, *,
                maps: tuple[NDArray[np.intp], NDArray[np.float64]] | None = None) -> ElementMap:
    """One isolator's :class:`ElementMap`, its row of :func:`element_maps` without the
    ground's columns.  ``isolator`` is one of ``system.isolators`` or its index (the
    index is the quicker: no search)."""
    if isinstance(isolator, (int, np.integer)):
        n = int(isolator)
    else:
        n = next(k for k, iso in enumerate(system.isolators) if iso is isolator)
    columns, local = element_maps(system) if maps is None else maps
    on = columns[n] >= 0
    return ElementMap(dofs=columns[n][on], local=local[n][:, on])


def element_maps(system: System, points=None) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
    """Every isolator's deflection map, batched over the isolators: the one element map.

    Each body's motion is carried to the point where the isolator acts on it
    (:attr:`~vibiso.model.system.Isolator.force_points`: its attachment point
    for the paper's formulation, the elastic centre for a bushing) by
    :func:`~vibiso.model.geometry.point_transfer` and turned to the isolator's
    local axes, with the sign +1 for body_a and -1 for body_b; the ground
    contributes no columns (see :func:`ground_map`).

    Returns
    -------
    columns : (nisolators, 12) int ndarray
        The global DOF of each column of ``local``: body_a's six, then
        body_b's; -1 for the ground's.
    local : (nisolators, 6, 12) ndarray
        The local deflection ``local @ [q_a; q_b]`` (the ground's columns zero).
    """
    return _element_maps(system, points)  # held by vibiso.engine.plan.Plan.element_maps


def element_points(system: System) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
    """``(nisolators, 2)`` the body index of each isolator's sides (-1: the ground) and
    ``(nisolators, 2, 3)`` the points where they act (:attr:`Isolator.force_points`),
    held by :attr:`vibiso.engine.plan.Plan.element_points`."""
    isolators = system.isolators
    n = len(isolators)
    index = system.body_index
    bodies = np.array([[index[i.body_a], index.get(i.body_b, -1)] for i in isolators],
                      dtype=np.intp).reshape(n, 2)
    # one flat list of (3,) arrays stacks far faster than a list of pairs of them
    points = np.array([p for i in isolators for p in i.force_points],
                      dtype=float).reshape(n, 2, 3)
    return bodies, points


def _element_maps(system: System, points=None) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
    isolators = system.isolators
    n = len(isolators)
    bodies, points = element_points(system) if points is None else points
    axes_t = np.array([i.axes for i in isolators], dtype=float).reshape(n, 3, 3) \
        .transpose(0, 2, 1)
    cogs = np.array([b.cog for b in system.bodies], dtype=float).reshape(-1, 3)
    local = np.zeros((n, 6, 12))
    for side, sign in ((0, 1.0), (1, -1.0)):
        on = bodies[:, side] >= 0
        arm = points[:, side] - cogs[np.where(on, bodies[:, side], 0)]
        skew_t = skew(arm.reshape(n, 3)).transpose(0, 2, 1)  # as in point_transfer
        block = np.zeros((n, 6, 6))
        block[:, :3, :3] = axes_t
        block[:, :3, 3:] = axes_t @ skew_t
        block[:, 3:, 3:] = axes_t
        local[:, :, 6 * side:6 * side + 6] = np.where(on[:, None, None], sign * block, 0.0)
    base = np.where(bodies >= 0, 6 * bodies, -1)
    columns = np.concatenate([base[:, :1] + np.arange(6), base[:, 1:] + np.arange(6)], axis=1)
    columns = np.where(np.repeat(bodies >= 0, 6, axis=1), columns, -1)
    return columns, local


def ground_map(isolator: Isolator) -> NDArray[np.float64]:
    """``(6, 6)``: local deflection per motion of the ground at ``point_b``.

    The gather rule with the ground as body_b and ``point_b`` as its
    reference point: ``-(rotation to local) @ point_transfer(on_b - point_b)``,
    which is minus the rotation for the paper's element (``on_b = point_b``)
    and carries the ground's motion to the elastic centre for a bushing.
    """
    on_b = isolator.force_points[1]
    return -block_rotation(isolator.axes).T @ point_transfer(on_b - isolator.point_b)


# --- the element's complex stiffness -------------------------------------------

def complex_stiffness(stiffness: NDArray | float, loss: NDArray | float,
                      damping: NDArray | float,
                      omega: NDArray[np.float64] | float) -> NDArray[np.complex128]:
    """``(nfreq, n, n)`` ``stiffness + i sign(w) loss + i w damping``: the one formula.

    For one element ``loss`` is ``eta K`` (``K (1 + i eta sign(w)) + i w C``); for
    the assembled matrices it is the structural damping matrix ``sum(eta_i K_i)``.
    Hysteretic damping is a loss per cycle, so at 0 Hz there is none.  With a
    scalar ``omega`` the result is ``(n, n)``, and the operands may be sparse.
    """
    w = np.asarray(omega, dtype=float)
    if w.ndim == 1 and isinstance(stiffness, np.ndarray) and isinstance(loss, np.ndarray) \
            and isinstance(damping, np.ndarray) \
            and all(x.ndim == 1 and x.dtype.kind == "f" for x in (stiffness, loss, damping)):
        # diagonal (modal) operands: the same numbers, written into one array instead of
        # summing four complex temporaries (the real part is the stiffness exactly)
        out = np.empty((len(w), 1, len(stiffness)), dtype=complex)
        out.real[:] = stiffness
        np.multiply(np.sign(w)[:, None, None], loss, out=out.imag)
        out.imag += w[:, None, None] * damping
        return out
    ws = float(w) if w.ndim == 0 else w[:, None, None]
    # a cast: the operands may be scipy sparse matrices, which have no types
    return cast("NDArray[np.complex128]", stiffness + 1j * np.sign(ws) * loss + 1j * ws * damping)


def _table_scaling(table: FrequencyTable, name: str,
                   omega: NDArray[np.float64]) -> NDArray[np.complex128]:
    ratio, loss = table.at(hertz(omega), name, warn=False)
    return complex_scaling(ratio, loss, omega)


def element_stiffness(iso: Isolator, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
    """``(nfreq, 6, 6)`` one isolator's local complex stiffness ``K*(w)``, no viscous part.

    ``K (1 + i eta sign(w))``, or with a frequency table ``K`` scaled per
    axis by its stiffness ratio and loss factor (see
    :func:`vibiso.model.frequency_table.complex_scaling`).
    """
    w = np.asarray(omega, dtype=float)
    if iso.table is None:
        return complex_stiffness(iso.stiffness, iso.loss_factor * iso.stiffness, 0.0, w)
    return iso.stiffness * _table_scaling(iso.table, iso.name, w)


def element_dynamic_stiffness(iso: Isolator, omega: NDArray[np.float64]
                              ) -> NDArray[np.complex128]:
    """``(nfreq, 6, 6)`` one isolator's local dynamic stiffness ``K*(w) + i w C``."""
    return type_stiffness((iso,), np.asarray(omega, dtype=float))[0]


@dataclass(frozen=True, eq=False)
class MountTypes:
    """Isolators grouped by mount type: equal stiffness, damping, loss factor and table.

    Attributes
    ----------
    representatives : tuple of Isolator
        One isolator of each type.
    type_of : (nisolators,) int ndarray
        The type of each isolator, in the order given.
    members : tuple of int ndarray
        The isolators of each type.
    """

    representatives: tuple[Isolator, ...]
    type_of: NDArray[np.intp]
    members: tuple[NDArray[np.intp], ...]


def mount_types(isolators: tuple[Isolator, ...] | list[Isolator]) -> MountTypes:
    """Group ``isolators`` by mount type, so each type's stiffness is evaluated once."""
    keys: dict[bytes, int] = {}
    type_of = np.empty(len(isolators), dtype=np.intp)
    representatives: list[Isolator] = []
    for n, iso in enumerate(isolators):
        key = b"".join([iso.stiffness.tobytes(), iso.damping.tobytes(),
                        np.array([iso.loss_factor, id(iso.table) if iso.table is not None
                                  else -1.0]).tobytes()])
        if key not in keys:
            keys[key] = len(representatives)
            representatives.append(iso)
        type_of[n] = keys[key]
    order = np.argsort(type_of, kind="stable")
    bounds = np.searchsorted(type_of[order], np.arange(len(representatives) + 1))
    members = tuple(order[bounds[t]:bounds[t + 1]] for t in range(len(representatives)))
    return MountTypes(representatives=tuple(representatives), type_of=type_of, members=members)


def type_stiffness(representatives: tuple[Isolator, ...],
                   omega: NDArray[np.float64]) -> NDArray[np.complex128]:
    """``(ntypes, nfreq, 6, 6)`` ``K*(w) + i w C`` of each mount type.

    Each table is interpolated once, silently: the analyses warn once per
    call with :func:`warn_outside_tables`.
    """
    w = np.asarray(omega, dtype=float)
    out = np.empty((len(representatives), len(w), 6, 6), dtype=complex)
    scalings: dict[int, NDArray[np.complex128]] = {}
    for t, iso in enumerate(representatives):
        if iso.table is None:
            out[t] = complex_stiffness(iso.stiffness, iso.loss_factor * iso.stiffness,
                                       iso.damping, w)
        else:
            if id(iso.table) not in scalings:
                scalings[id(iso.table)] = _table_scaling(iso.table, iso.name, w)
            out[t] = iso.stiffness * scalings[id(iso.table)] + 1j * w[:, None, None] * iso.damping
    return out


def warn_outside_tables(isolators: tuple[Isolator, ...] | list[Isolator],
                        frequencies_hz: NDArray[np.float64]) -> None:
    """One :class:`~vibiso.errors.FrequencyTableWarning` for all isolators whose
    table does not cover some of ``frequencies_hz`` (their end values are held)."""
    f = np.asarray(frequencies_hz, dtype=float)
    names, counts, tables = [], {}, {}
    for iso in isolators:
        if iso.table is None:
            continue
        if id(iso.table) not in counts:
            table = iso.table.frequencies_hz
            counts[id(iso.table)] = int(((f > 0) & ((f < table[0]) | (f > table[-1]))).sum())
        if counts[id(iso.table)]:
            names.append(iso.name)
            tables[id(iso.table)] = iso.table
    if names:
        shown = ", ".join(names[:5]) + (f" and {len(names) - 5} more" if len(names) > 5 else "")
        outside = sorted({counts[key] for key in tables})
        ranges = "; ".join(f"{t.frequencies_hz[0]:g} to {t.frequencies_hz[-1]:g} Hz"
                           f"{', ' + t.source if t.source else ''}" for t in tables.values())
        warnings.warn(f"{shown}: {'/'.join(map(str, outside))} of {len(f)} frequencies are "
                      f"outside {'its' if len(names) == 1 else 'their'} frequency table "
                      f"({ranges}); the end values are held", FrequencyTableWarning,
                      stacklevel=3)


# --- deflections and forces of many isolators ------------------------------------

def positions(system: System, isolators: tuple[Isolator, ...] | list[Isolator]
              ) -> NDArray[np.intp]:
    """The index in ``system.isolators`` of each of ``isolators`` (the same objects)."""
    where = {id(iso): k for k, iso in enumerate(system.isolators)}
    return np.array([where[id(iso)] for iso in isolators], dtype=np.intp)


def element_rows(columns: NDArray[np.intp], blocks: NDArray[np.float64], ndof: int
                 ) -> scipy.sparse.csr_matrix:
    """``(nrows * n, ndof)`` sparse matrix of ``n`` isolators' row blocks ``(n, nrows, 12)``
    of :func:`element_maps` shape (a map ``G_e``, or ``R_e G_e``, ``B K_e G_e``), placed at
    their ``(n, 12)`` ``columns`` (the ground's, -1, dropped)."""
    n, height = blocks.shape[:2]
    keep = np.broadcast_to(columns[:, None, :] >= 0, blocks.shape)
    rows = np.broadcast_to(np.arange(height * n).reshape(n, height, 1), blocks.shape)
    cols = np.broadcast_to(columns[:, None, :], blocks.shape)
    return scipy.sparse.csr_matrix((blocks[keep], (rows[keep], cols[keep])),
                                   shape=(height * n, ndof))


def deflection_map(system: System, isolators: tuple[Isolator, ...] | list[Isolator], *,
                   maps: tuple[NDArray[np.intp], NDArray[np.float64]] | None = None
                   ) -> scipy.sparse.csr_matrix:
    """``(6 nisolators, ndof)`` sparse: the local deflections ``G q`` of ``isolators``."""
    if not len(isolators):
        return scipy.sparse.csr_matrix((0, system.ndof))
    columns, local = element_maps(system) if maps is None else maps
    chosen = positions(system, isolators)
    return element_rows(columns[chosen], local[chosen], system.ndof)


def isolator_forces(isolators: tuple[Isolator, ...] | list[Isolator],
                    omega: NDArray[np.float64], deflections: NDArray[np.complex128],
                    types: MountTypes | None = None) -> NDArray[np.complex128]:
    """``(nfreq, nisolators, 6, nloads)`` local forces ``-Z_e(w) d`` on body_a.

    Parameters
    ----------
    isolators : sequence of Isolator
    omega : (nfreq,) ndarray
    deflections : (nfreq, nisolators, 6, nloads) complex ndarray
    types : MountTypes, optional
        :func:`mount_types` of ``isolators``, if already known.
    """
    types = mount_types(isolators) if types is None else types
    stiffness = type_stiffness(types.representatives, omega)
    out = np.empty(deflections.shape, dtype=complex)
    if len(types.members) == 1:  # one mount type: no gather, no temporaries
        np.matmul(stiffness[0][:, None], deflections, out=out)
        return np.negative(out, out=out)
    for t, members in enumerate(types.members):
        out[:, members] = stiffness[t][:, None] @ deflections[:, members]
    return np.negative(out, out=out)


@dataclass(frozen=True, eq=False)
class GroundForceMap:
    """What to observe for grounded isolators' forces on the foundation, and how to finish.

    An isolator without a table has the force ``B K G q (1 + i eta sign(w)) + i w B C G q``
    (``B`` its rotation to global axes): two fixed real maps of the motion,
    observed in the solve, then one complex factor each.  A tabled one is
    observed by its deflection ``G q``, to which ``K*(w)`` is applied after.

    Attributes
    ----------
    observe : (nrows, ndof) sparse matrix
        Rows of ``B K G`` (plain isolators), ``B C G`` (plain, damped), ``G`` (tabled).
    """

    observe: scipy.sparse.csr_matrix
    isolators: tuple[Isolator, ...]
    plain: NDArray[np.intp]
    damped: NDArray[np.intp]
    tabled: NDArray[np.intp]

    def forces(self, omega: NDArray[np.float64],
               observed: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """``(nfreq, nisolators, 6, nloads)`` global forces on the ground from ``observed``
        (the solve's ``(nfreq, nrows, nloads)`` outputs of :attr:`observe`)."""
        nf, _, nl = observed.shape
        blocks = observed.reshape(nf, -1, 6, nl)
        n_plain, n_damped = len(self.plain), len(self.damped)
        eta = np.array([self.isolators[n].loss_factor for n in self.plain])
        if n_plain and np.all(eta == eta[0]):  # one loss factor: one factor per frequency
            eta = eta[:1]
        factor = complex_stiffness(np.ones(len(eta)), eta, np.zeros(len(eta)), omega)[:, 0]
        if n_plain == len(self.isolators) and not n_damped:
            return blocks * factor[:, :, None, None]
        out = np.empty((nf, len(self.isolators), 6, nl), dtype=complex)
        out[:, self.plain] = blocks[:, :n_plain] * factor[:, :, None, None]
        if n_damped:
            viscous = complex_stiffness(0.0, 0.0, 1.0, omega)[:, :, :, None]  # i w
            out[:, self.damped] += blocks[:, n_plain:n_plain + n_damped] * viscous
        if len(self.tabled):
            tabled = [self.isolators[n] for n in self.tabled]
            on_a = isolator_forces(tabled, omega, blocks[:, n_plain + n_damped:])
            if len(self.tabled) == len(self.isolators):  # no gather, no temporaries
                return ground_forces(tabled, on_a, out=out)
            out[:, self.tabled] = ground_forces(tabled, on_a)
        return out


def ground_forces(grounded: tuple[Isolator, ...] | list[Isolator], on_a: NDArray,
                  out: NDArray | None = None) -> NDArray:
    """``(..., ngrounded, 6, nloads)`` global forces on the foundation of grounded isolators
    from their local forces on body_a, ``on_a`` of the same shape (real or complex): the
    opposite force, ``-B f``, turned to global axes by each isolator's rotation ``B``.

    The one path from an isolator's force to the foundation's: statics, the load
    responses and :class:`GroundForceMap` (its tabled isolators) all finish here.
    """
    rotations = np.array([block_rotation(iso.axes) for iso in grounded],
                         dtype=float).reshape(-1, 6, 6)
    on_a = np.ascontiguousarray(on_a)
    if out is None:
        out = np.empty(on_a.shape, dtype=on_a.dtype)
    if on_a.dtype.kind == "c":
        # a real rotation times a complex force: one real product on the float views
        # (real and imaginary parts as columns; a mixed real-complex product is slow)
        np.matmul(rotations, on_a.view(float), out=out.view(float))
    else:
        np.matmul(rotations, on_a, out=out)
    return np.negative(out, out=out)


def ground_force_map(system: System, grounded: tuple[Isolator, ...] | list[Isolator], *,
                     maps: tuple[NDArray[np.intp], NDArray[np.float64]] | None = None
                     ) -> GroundForceMap:
    """The :class:`GroundForceMap` of the grounded isolators ``grounded``."""
    grounded = tuple(grounded)
    plain = np.array([n for n, iso in enumerate(grounded) if iso.table is None], dtype=np.intp)
    damped = np.array([n for n in plain if np.any(grounded[n].damping)], dtype=np.intp)
    tabled = np.array([n for n, iso in enumerate(grounded) if iso.table is not None],
                      dtype=np.intp)
    columns, local = element_maps(system) if maps is None else maps
    chosen = positions(system, grounded)
    columns, local = columns[chosen], local[chosen]
    rotations = np.array([block_rotation(iso.axes) for iso in grounded],
                         dtype=float).reshape(-1, 6, 6)
    stiffness = np.array([iso.stiffness for iso in grounded], dtype=float).reshape(-1, 6, 6)
    damping = np.array([iso.damping for iso in grounded], dtype=float).reshape(-1, 6, 6)
    blocks = np.concatenate([rotations[plain] @ stiffness[plain] @ local[plain],
                             rotations[damped] @ damping[damped] @ local[damped],
                             local[tabled]])
    order = np.concatenate([plain, damped, tabled])
    observe = element_rows(columns[order], blocks, system.ndof)
    return GroundForceMap(observe=observe, isolators=grounded, plain=plain, damped=damped,
                          tabled=tabled)
