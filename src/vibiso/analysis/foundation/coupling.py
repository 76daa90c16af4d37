"""A flexible foundation under the grounded isolators.

The paper's foundation is rigid.  A ship's hull or a building floor is not:
the force that reaches it depends on its receptance at the points where the
isolators stand.  A :class:`Foundation` is that receptance matrix against
frequency, for three translations or all six DOFs per point, in global axes;
it comes from a table (arrays, or the files read by
:mod:`vibiso.analysis.foundation.sources`) or from an analytic model
(:meth:`Foundation.springs`, :meth:`Foundation.infinite_plate`).

:func:`foundation_response` couples it to a system by frequency-based
substructuring at the attachment DOFs and gives the forces into the
foundation, its motion there and the power transmitted into it.  The
comparison with a machine bolted down without the mounting, the insertion
loss, is in :mod:`vibiso.analysis.foundation.insertion`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...model import coerce
from ...engine.assembly import element_dynamic_stiffness, element_map
from ...errors import AnalysisError, ModelError, did_you_mean
from ...model.geometry import block_rotation, point_transfer
from ...model.labels import DOF_NAMES, LOAD_NAMES
from ..response import check_static, frequency_grid, load_vector
from ...engine.solvers import CHUNK_ENTRIES

if TYPE_CHECKING:
    from ...model.system import Isolator, System

__all__ = ["Foundation", "FoundationResponse", "foundation_response", "POINT_DOFS"]

#: The DOF names of one attachment point, for 3 or 6 DOFs per point.
POINT_DOFS = {3: DOF_NAMES[:3], 6: DOF_NAMES}
#: Relative slack allowed when a frequency is compared with a table's ends.
_RANGE_SLACK = 1e-9
#: Points closer than this fraction of the model's size are the same point.
_POSITION_TOLERANCE = 1e-6


class AnalyticReceptance(Protocol):
    """A foundation model that gives its receptance at any angular frequency."""

    def receptance(self, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
        """``(nfreq, n, n)`` receptance at the angular frequencies ``omega``."""


@dataclass(frozen=True, eq=False)
class Foundation:
    """The receptance of a foundation at the isolators' ground attachment points.

    Row and column ``dofs * k + j`` of the matrix is DOF ``j`` (x, y, z and,
    with six DOFs, rx, ry, rz; global axes) of point ``k``: m/N, rad/N,
    m/(N m), rad/(N m).  A zero row and column is a rigid direction.  With
    three DOFs per point the foundation does not turn at the points: the
    isolators' moments go into it but do no work.

    Parameters
    ----------
    points : sequence of str
        One label per point.  Without ``positions`` the labels are the names
        of the grounded isolators, each isolator its own point.
    dofs : {3, 6}
        DOFs per point.
    frequencies_hz : (nfreq,) array_like, optional
        Strictly increasing, >= 0: the grid of ``receptance``.
    receptance : (nfreq, n, n) array_like of complex, optional
        ``n = dofs * len(points)``.  Between the grid's frequencies the real
        and imaginary parts are interpolated linearly in frequency; outside
        it there is no value (an :class:`~vibiso.errors.AnalysisError`).
    positions : (npoints, 3) array_like, optional
        Where the points are: every grounded isolator is then attached to the
        point at its ``point_b`` (several isolators may share one).
    model : AnalyticReceptance, optional
        Instead of ``frequencies_hz`` and ``receptance``: a model evaluated
        at each frequency (see :mod:`vibiso.analysis.foundation.sources`).
    source : str
        Where the data came from, for messages.
    """

    points: tuple[str, ...]
    dofs: int = 3
    frequencies_hz: NDArray[np.float64] | None = None
    receptance: NDArray[np.complex128] | None = None
    positions: NDArray[np.float64] | None = None
    model: AnalyticReceptance | None = None
    source: str = ""

    def __post_init__(self) -> None:
        points = (self.points,) if isinstance(self.points, str) else tuple(self.points)
        if not points or not all(isinstance(p, str) and p for p in points):
            raise ModelError(f"expected a list of point labels, got {self.points!r}",
                             key="points")
        if len(set(points)) != len(points):
            raise ModelError("point labels must be unique", key="points")
        object.__setattr__(self, "points", points)
        if self.dofs not in POINT_DOFS:
            raise ModelError(f"expected 3 or 6 DOFs per point, got {self.dofs!r}", key="dofs")
        if self.positions is not None:
            pos = coerce.as_float_array(self.positions, "positions")
            if pos.shape != (len(points), 3):
                raise ModelError(f"expected {len(points)} rows of 3 coordinates, got shape "
                                 f"{pos.shape}", key="positions")
            object.__setattr__(self, "positions", pos)
        if (self.model is None) == (self.receptance is None):
            raise ModelError("give either a receptance table (frequencies_hz, receptance) or "
                             "an analytic model", key="receptance")
        if self.receptance is None:
            return
        freq = coerce.as_float_array(self.frequencies_hz, "frequencies_hz")
        if freq.ndim != 1 or freq.size == 0 or freq[0] < 0 or np.any(np.diff(freq) <= 0):
            raise ModelError("frequencies must be a list >= 0 Hz, strictly increasing",
                             key="frequencies_hz")
        values = np.asarray(self.receptance, dtype=complex)
        n = self.size
        if values.shape != (len(freq), n, n):
            raise ModelError(
                f"expected shape ({len(freq)}, {n}, {n}): {len(freq)} frequencies, "
                f"{len(points)} points x {self.dofs} DOFs, got {values.shape}", key="receptance")
        if not np.all(np.isfinite(values)):
            raise ModelError("values must be finite", key="receptance")
        object.__setattr__(self, "frequencies_hz", freq)
        object.__setattr__(self, "receptance", values)

    @property
    def size(self) -> int:
        """Number of attachment DOFs, ``dofs * len(points)``."""
        return self.dofs * len(self.points)

    @property
    def dof_labels(self) -> tuple[str, ...]:
        """``"<point>.<dof>"`` in the matrix's order."""
        return tuple(f"{p}.{d}" for p in self.points for d in POINT_DOFS[self.dofs])

    @classmethod
    def from_mobility(cls, points: Sequence[str], frequencies_hz: ArrayLike,
                      mobility: ArrayLike, *, dofs: int = 3,
                      positions: ArrayLike | None = None, source: str = "") -> Foundation:
        """A tabulated foundation from its mobility ``Y = i w R`` (m/(N s), ...).

        0 Hz is not allowed: a mobility says nothing about the static receptance.
        """
        freq = coerce.as_float_array(frequencies_hz, "frequencies_hz")
        if np.any(freq <= 0):
            raise ModelError("a mobility needs frequencies > 0 Hz to become a receptance",
                             key="frequencies_hz")
        values = np.asarray(mobility, dtype=complex)
        if values.ndim != 3 or len(values) != freq.size:
            raise ModelError(f"expected ({freq.size}, n, n) values, got shape {values.shape}",
                             key="mobility")
        return cls(points=tuple(points), dofs=dofs, frequencies_hz=freq,
                   receptance=values / (2j * np.pi * freq)[:, None, None],
                   positions=positions, source=source)

    @classmethod
    def springs(cls, points: Sequence[str], stiffness: ArrayLike, loss_factor: float = 0.0,
                *, positions: ArrayLike | None = None) -> Foundation:
        """Uncoupled springs: see :class:`vibiso.analysis.foundation.sources.Springs`."""
        from .sources import Springs
        model = Springs(stiffness=stiffness, loss_factor=loss_factor, npoints=len(points))
        return cls(points=tuple(points), dofs=model.dofs, positions=positions, model=model,
                   source="uncoupled springs")

    @classmethod
    def infinite_plate(cls, points: Sequence[str], thickness: float, youngs_modulus: float,
                       density: float, poisson_ratio: float = 0.3, *,
                       positions: ArrayLike | None = None, normal: ArrayLike = (0, 0, 1),
                       coupled: bool = False) -> Foundation:
        """An infinite thin plate: see :class:`vibiso.analysis.foundation.sources.InfinitePlate`.

        With ``coupled`` the points' transfer receptances are included, which
        needs their ``positions``.
        """
        from .sources import InfinitePlate
        if coupled and positions is None:
            raise ModelError("the coupled plate needs the points' positions", key="positions")
        model = InfinitePlate(thickness=thickness, youngs_modulus=youngs_modulus,
                              density=density, poisson_ratio=poisson_ratio, normal=normal,
                              positions=positions if coupled else None, npoints=len(points))
        return cls(points=tuple(points), dofs=3, positions=positions, model=model,
                   source=f"infinite plate {thickness * 1e3:g} mm")

    def receptance_at(self, frequencies_hz: ArrayLike) -> NDArray[np.complex128]:
        """``(nfreq, n, n)`` receptance at the given frequencies (Hz)."""
        f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
        if self.model is not None:
            out = np.asarray(self.model.receptance(2 * np.pi * f), dtype=complex)
            if out.shape != (len(f), self.size, self.size):
                raise AnalysisError(f"the foundation's model gives receptances of shape "
                                    f"{out.shape}, not ({len(f)}, {self.size}, {self.size})")
            return out
        table = self.frequencies_hz
        slack = _RANGE_SLACK * max(table[-1], 1.0)
        outside = (f < table[0] - slack) | (f > table[-1] + slack)
        if outside.any():
            raise AnalysisError(
                f"the foundation{' (' + self.source + ')' if self.source else ''} has data from "
                f"{table[0]:g} to {table[-1]:g} Hz; {int(outside.sum())} of {len(f)} "
                f"frequencies are outside (e.g. {f[outside][0]:g} Hz)")
        clipped = np.clip(f, table[0], table[-1])
        if len(table) == 1:
            return np.broadcast_to(self.receptance, (len(f), self.size, self.size)).copy()
        # linear in frequency on the real and imaginary parts, entry by entry
        hi = np.clip(np.searchsorted(table, clipped, side="right"), 1, len(table) - 1)
        lo = hi - 1
        t = ((clipped - table[lo]) / (table[hi] - table[lo]))[:, None, None]
        return (1 - t) * self.receptance[lo] + t * self.receptance[hi]

    def dynamic_stiffness_at(self, frequencies_hz: ArrayLike) -> NDArray[np.complex128]:
        """``(nfreq, n, n)`` ``Z_f = R_f^-1``; an error where the receptance is singular."""
        r = self.receptance_at(frequencies_hz)
        try:
            return np.linalg.inv(r)
        except np.linalg.LinAlgError:
            raise AnalysisError("the foundation's receptance is singular (a rigid direction): "
                                "it has no dynamic stiffness") from None


@dataclass(frozen=True, eq=False)
class FoundationResponse:
    """A system's response on a flexible foundation, per unit of the excitation.

    Attributes
    ----------
    frequencies_hz : (nfreq,) ndarray
    points : tuple of str
        The foundation's attachment points.
    positions : (npoints, 3) ndarray
    point_dofs : tuple of str
        The DOFs of each point: ``("x", "y", "z")`` or all six.
    forces : (nfreq, npoints, ndofs) complex ndarray
        Force (and moment) the machine's side applies to the foundation, N (N m).
    displacements_at_points : (nfreq, npoints, ndofs) complex ndarray
        The foundation's motion at the points, m (rad).
    dof_labels : tuple of str
        The labels of ``displacements``.
    displacements : (nfreq, nlabels) complex ndarray
        The bodies' CoG motion.
    input_power : (nfreq,) ndarray
        ``1/2 Re(F . v*)`` of the excitation, W.
    excitation : dict of str to complex
    """

    frequencies_hz: NDArray[np.float64]
    points: tuple[str, ...]
    positions: NDArray[np.float64]
    point_dofs: tuple[str, ...]
    forces: NDArray[np.complex128]
    displacements_at_points: NDArray[np.complex128]
    dof_labels: tuple[str, ...]
    displacements: NDArray[np.complex128]
    input_power: NDArray[np.float64]
    excitation: dict[str, complex]

    @property
    def velocities(self) -> NDArray[np.complex128]:
        """``(nfreq, npoints, ndofs)`` the foundation's velocity at the points, ``i w u``."""
        omega = 2 * np.pi * self.frequencies_hz
        return 1j * omega[:, None, None] * self.displacements_at_points

    @property
    def power(self) -> NDArray[np.float64]:
        """``(nfreq, npoints)`` time-average power into the foundation at each point, W:
        ``1/2 Re(F . v*)`` over the point's DOFs."""
        return 0.5 * np.real(self.forces * np.conj(self.velocities)).sum(axis=2)

    @property
    def total_power(self) -> NDArray[np.float64]:
        """``(nfreq,)`` power into the foundation, W."""
        return self.power.sum(axis=1)

    def component(self, name: str) -> NDArray[np.complex128]:
        """``(nfreq, npoints)`` one force component, e.g. ``"Fz"``."""
        names = LOAD_NAMES[:len(self.point_dofs)]
        if name not in names:
            raise AnalysisError(f'unknown component "{name}"{did_you_mean(name, names)}; '
                                f"known: {', '.join(names)}")
        return self.forces[:, :, names.index(name)]


def _excitation(input: str | Mapping[str, complex]) -> dict[str, complex]:
    out = {input: 1.0 + 0j} if isinstance(input, str) else \
        {label: complex(amp) for label, amp in input.items()}
    if not out:
        raise AnalysisError("give at least one input")
    return out


def _attachments(system: System, foundation: Foundation) -> tuple[list[Isolator], list[int],
                                                                  NDArray[np.float64]]:
    """The grounded isolators, the point each stands on, and the points' positions."""
    grounded = [iso for iso in system.isolators if iso.grounded]
    if not grounded:
        raise AnalysisError('the model has no isolator to the ground (body_b = "ground")')
    if foundation.positions is None:
        names = [iso.name for iso in grounded]
        unknown = [p for p in foundation.points if p not in names]
        missing = [n for n in names if n not in foundation.points]
        if unknown or missing or len(names) != len(foundation.points):
            detail = "; ".join(part for part in (
                unknown and "unknown: " + ", ".join(
                    f'"{p}"{did_you_mean(p, names)}' for p in unknown),
                missing and "missing: " + ", ".join(missing)) if part)
            raise ModelError(
                f"the foundation has {len(foundation.points)} points and the model "
                f"{len(names)} grounded isolators; without positions each point is named "
                f"after one grounded isolator ({detail})", key="foundation.points")
        index = [foundation.points.index(iso.name) for iso in grounded]
        positions = np.array([grounded[names.index(p)].point_b for p in foundation.points])
        return grounded, index, positions
    positions = foundation.positions
    scale = max(1.0, np.abs(positions).max(),
                max(np.abs(iso.point_b).max() for iso in grounded))
    index = []
    for iso in grounded:
        dist = np.linalg.norm(positions - iso.point_b, axis=1)
        if dist.min() > _POSITION_TOLERANCE * scale:
            raise ModelError(f'isolator "{iso.name}" stands at {iso.point_b.tolist()}, which is '
                             f"no point of the foundation (the nearest, "
                             f'"{foundation.points[int(dist.argmin())]}", is {dist.min():.3g} m '
                             "away)", key="foundation.positions")
        index.append(int(dist.argmin()))
    unused = [p for k, p in enumerate(foundation.points) if k not in index]
    if unused:
        raise ModelError(f"no grounded isolator stands on the points {', '.join(unused)}",
                         key="foundation.positions")
    return grounded, index, positions


def _ground_side(iso: Isolator) -> NDArray[np.float64]:
    """(6, 6): the isolator's local deflection from the motion of its ground point.

    The ground's motion is evaluated where the isolator's formulation
    measures it (:attr:`~vibiso.model.system.Isolator.force_points`): at
    ``point_b`` itself in the paper's formulation, carried rigidly from
    ``point_b`` to the elastic centre for a bushing.
    """
    on_b = iso.force_points[1]
    return -block_rotation(iso.axes).T @ point_transfer(on_b - iso.point_b)


def _check_load(system: System, excitation: dict[str, complex]) -> NDArray[np.complex128]:
    return np.asarray(sum(amp * load_vector(system, label)
                          for label, amp in excitation.items()), dtype=complex)


def _power(load: NDArray[np.complex128], q: NDArray[np.complex128],
           omega: NDArray[np.float64]) -> NDArray[np.float64]:
    return 0.5 * np.real(load[None] * np.conj(1j * omega[:, None] * q)).sum(axis=1)


def _solve_coupled(system: System, maps: list, omega: NDArray[np.float64],
                   recept: NDArray[np.complex128],
                   load: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """``(nfreq, ndof + nc)``: ``[q; f]`` at the angular frequencies ``omega``."""
    nfreq, ndof, nc = len(omega), system.ndof, recept.shape[1]
    z_qq = system.matrices.dynamic_stiffness(omega)
    z_qu = np.zeros((nfreq, ndof, nc), dtype=complex)
    z_uq = np.zeros((nfreq, nc, ndof), dtype=complex)
    z_uu = np.zeros((nfreq, nc, nc), dtype=complex)
    for iso, emap, cols, g_u in maps:
        z_e = element_dynamic_stiffness(iso, omega)
        z_qu[:, emap.dofs[:, None], cols[None, :]] += emap.local.T @ z_e @ g_u
        z_uq[:, cols[:, None], emap.dofs[None, :]] += g_u.T @ z_e @ emap.local
        z_uu[:, cols[:, None], cols[None, :]] += g_u.T @ z_e @ g_u
    coupled = np.block([[z_qq, z_qu @ recept], [z_uq, np.eye(nc) + z_uu @ recept]])
    rhs = np.concatenate([load, np.zeros(nc)])
    try:
        return np.linalg.solve(coupled, np.broadcast_to(rhs[:, None],
                                                        (nfreq, ndof + nc, 1)))[..., 0]
    except np.linalg.LinAlgError:
        raise AnalysisError("the coupled system is singular at some frequency (a motion that "
                            "meets no spring, or 0 Hz on a foundation with no static "
                            "stiffness)") from None


def foundation_response(system: System, foundation: Foundation, frequencies_hz: ArrayLike,
                        input: str | Mapping[str, complex]) -> FoundationResponse:
    """The system on the flexible foundation: forces, velocities and power into it.

    The grounded isolators' lower ends move with the foundation, ``u = R_f f``
    with ``f`` the forces they apply to it.  With the attachment DOFs ``u``
    added, the isolators give a dynamic stiffness ``[[Z_qq, Z_qu], [Z_uq,
    Z_uu]]`` and the coupled equations (the interface-force form of
    frequency-based substructuring) are::

        [[Z_qq, Z_qu R_f], [Z_uq, I + Z_uu R_f]] [q; f] = [F; 0]

    which needs no inverse of ``R_f``, so rigid directions (zero rows) are
    allowed, and ``R_f = 0`` is the rigid foundation.

    Parameters
    ----------
    system : System
    foundation : Foundation
    frequencies_hz : (nfreq,) array_like
    input : str or mapping of str to complex
        A unit load label (``"machine.Fz"``) or a load case, as for
        :func:`vibiso.analysis.response.transmitted_forces`.

    Returns
    -------
    FoundationResponse
    """
    excitation = _excitation(input)
    load = _check_load(system, excitation)
    grounded, index, positions = _attachments(system, foundation)
    freq = frequency_grid(frequencies_hz)
    if np.any(freq == 0):
        check_static(system, freq)
    omega = 2 * np.pi * freq
    recept = foundation.receptance_at(freq)
    ndof, nc, k = system.ndof, foundation.size, foundation.dofs
    maps = [(iso, element_map(system, iso), np.arange(k * point, k * point + k),
             _ground_side(iso)[:, :k])  # rotations held when k == 3
            for iso, point in zip(grounded, index)]
    x = np.empty((len(freq), ndof + nc), dtype=complex)
    chunk = max(1, CHUNK_ENTRIES // (ndof + nc) ** 2)
    for start in range(0, len(freq), chunk):
        part = slice(start, start + chunk)
        x[part] = _solve_coupled(system, maps, omega[part], recept[part], load)
    q, f = x[:, :ndof], x[:, ndof:]
    u = np.einsum("fab,fb->fa", recept, f)
    shape = (len(freq), len(foundation.points), k)
    return FoundationResponse(
        frequencies_hz=freq, points=foundation.points, positions=positions,
        point_dofs=POINT_DOFS[k], forces=f.reshape(shape),
        displacements_at_points=u.reshape(shape), dof_labels=system.dof_labels,
        displacements=q, input_power=_power(load, q, omega), excitation=excitation)
