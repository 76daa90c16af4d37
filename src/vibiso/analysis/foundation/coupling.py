"""The system on a flexible foundation: forces, motion and power at the points.

:func:`foundation_response` couples a :class:`~.base.Foundation` to a system
by frequency-based substructuring in its dual (interface-force) form.  The
machine is solved on a rigid ground through the one solver dispatch
(:func:`vibiso.engine.solvers.solve`), for the real loads and for unit local
forces at the body ends of the grounded isolators; then, per frequency, only
the small interface problem with the foundation's receptance is solved.  The
comparison with the machine bolted down without the mounting, the insertion
loss, is in :mod:`.insertion`.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse
from numpy.typing import ArrayLike, NDArray

from ...engine.condensed import outer_positions
from ...engine.elements import deflection_map, ground_map, mount_types, type_stiffness
from ...engine.plan import Plan, plan_for
from ...engine.solvers import CHUNK_ENTRIES, choose_method, solve
from ...errors import AnalysisError, FrequencyTableWarning, did_you_mean
from ...model.foundation import POINT_DOFS, Foundation
from ...model.labels import LOAD_NAMES
from ...model.units import angular
from ..harmonic import HarmonicResponse
from ..response import check_static, default_excitation, frequency_grid
from .base import receptance_at
from .interface import (
    attachments,
    combined_load,
    excitation_of,
    foundation_frequencies,
    input_power,
    model_foundation,
)

if TYPE_CHECKING:
    from ...model.system import System

__all__ = ["FoundationResponse", "foundation_response", "interface_maps"]


@dataclass(frozen=True, eq=False)
class FoundationResponse(HarmonicResponse):
    """A system's response on a flexible foundation, per unit of the excitation.

    A :class:`~vibiso.analysis.harmonic.HarmonicResponse` with one input, the
    load case (its label, or ``"load case"`` for a combination), so that
    ``values`` is ``(nfreq, noutputs, 1)``.  Its outputs are, in order,
    ``"<point>.Fx"`` ... (the force on the foundation at each point, as many
    components as :attr:`point_dofs`), ``"<point>.x"`` ... (the foundation's
    motion at each point), then :attr:`dof_labels` (the bodies' CoG motion).
    The array attributes below are views of ``values`` at that one input.

    Sign convention: ``forces`` are what the machine's side applies *to the
    foundation* (the opposite of the isolators' forces on their body_a).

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
    inputs : tuple of str
        One label: the load case.
    method : str
        The solver path that solved the machine (see :func:`vibiso.engine.solvers.solve`).
    """

    points: tuple[str, ...] = ()
    positions: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 3)))
    point_dofs: tuple[str, ...] = ()
    dof_labels: tuple[str, ...] = ()
    input_power: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    excitation: dict[str, complex] = field(default_factory=dict)

    @classmethod
    def from_parts(cls, *, frequencies_hz: NDArray[np.float64], points: tuple[str, ...],
                   positions: NDArray[np.float64], point_dofs: tuple[str, ...],
                   forces: NDArray[np.complex128],
                   displacements_at_points: NDArray[np.complex128],
                   dof_labels: tuple[str, ...], displacements: NDArray[np.complex128],
                   input_power: NDArray[np.float64], excitation: dict[str, complex],
                   method: str) -> FoundationResponse:
        """The response from its parts, each without the input axis.

        Parameters
        ----------
        forces, displacements_at_points : (nfreq, npoints, ndofs) complex ndarray
        displacements : (nfreq, nlabels) complex ndarray
        """
        nf = len(frequencies_hz)
        values = np.concatenate([forces.reshape(nf, -1), displacements_at_points.reshape(nf, -1),
                                 displacements.reshape(nf, -1)], axis=1)[..., None]
        components = LOAD_NAMES[:len(point_dofs)]
        outputs = (*(f"{p}.{c}" for p in points for c in components),
                   *(f"{p}.{d}" for p in points for d in point_dofs), *dof_labels)
        inputs = tuple(excitation) if len(excitation) == 1 else ("load case",)
        return cls(frequencies_hz=frequencies_hz, values=values, outputs=outputs,
                   inputs=inputs, method=method, points=tuple(points), positions=positions,
                   point_dofs=tuple(point_dofs), dof_labels=tuple(dof_labels),
                   input_power=input_power, excitation=excitation)

    def _at_points(self, block: int) -> NDArray[np.complex128]:
        count = len(self.points) * len(self.point_dofs)
        part = self.values[:, block * count:(block + 1) * count, 0]
        return part.reshape(len(self.frequencies_hz), len(self.points), len(self.point_dofs))

    @property
    def forces(self) -> NDArray[np.complex128]:
        """``(nfreq, npoints, ndofs)`` force (and moment) on the foundation at the points."""
        return self._at_points(0)

    @property
    def displacements_at_points(self) -> NDArray[np.complex128]:
        """``(nfreq, npoints, ndofs)`` the foundation's motion at the points."""
        return self._at_points(1)

    @property
    def displacements(self) -> NDArray[np.complex128]:
        """``(nfreq, nlabels)`` the bodies' CoG motion."""
        return self.values[:, 2 * len(self.points) * len(self.point_dofs):, 0]

    @property
    def velocities(self) -> NDArray[np.complex128]:
        """``(nfreq, npoints, ndofs)`` the foundation's velocity at the points, ``i w u``."""
        return 1j * angular(self.frequencies_hz)[:, None, None] * self.displacements_at_points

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


def interface_maps(system: System, foundation: Foundation):
    """The maps of the grounded isolators' local deflections ``d = L q + G u``.

    Returns
    -------
    body_side : (6 nisolators, ndof) sparse matrix
        ``L``: from the bodies' CoG motion ``q``
        (:func:`vibiso.engine.elements.deflection_map`).
    ground_side : (6 nisolators, nc) ndarray
        ``G``: from the foundation's motion ``u`` at its points
        (:func:`vibiso.engine.elements.ground_map`; with three DOFs per point
        the foundation does not turn).
    """
    att = attachments(system, foundation)
    k = foundation.dofs
    ground = np.zeros((6 * len(att.isolators), foundation.size))
    for j, (iso, point) in enumerate(zip(att.isolators, att.point_index)):
        ground[6 * j:6 * j + 6, k * point:k * point + k] = ground_map(iso)[:, :k]
    return deflection_map(system, att.isolators), ground


def foundation_response(system: System, foundation: Foundation | None = None,
                        frequencies_hz: ArrayLike | None = None,
                        inputs: str | Mapping[str, complex] | None = None, *,
                        method: str = "auto", plan: Plan | None = None) -> FoundationResponse:
    """The system on the flexible foundation: forces, velocities and power into it.

    The grounded isolators' lower ends move with the foundation, ``u = R_f f``
    with ``f`` the forces they apply to it.  Their local deflections are
    ``d = L q + G u`` (:func:`interface_maps`) and their dynamic stiffness
    ``Z_e`` (block-diagonal).  With ``H`` the machine's receptance on a rigid
    ground, solved by :func:`vibiso.engine.solvers.solve` for the loads ``F``
    and the forces ``L^T Z_e G`` of unit ground motions, observed at ``L``::

        f_0 = -G^T Z_e L H F                 (the forces on a rigid ground)
        Y   = G^T (Z_e - Z_e L H L^T Z_e) G  (the machine's interface stiffness)
        (I + Y R_f) f = f_0,   u = R_f f

    and then the bodies' motion by a second solve, for the loads
    ``F - L^T Z_e G u`` (one per frequency).  No inverse of ``R_f`` is
    formed, so rigid directions (zero rows) and low-rank receptances are
    allowed, and ``R_f = 0`` is exactly the rigid foundation.

    Parameters
    ----------
    system : System
    foundation : Foundation, optional
        Default the model's ``[foundation]`` (``system.foundation``).
    frequencies_hz : (nfreq,) array_like, optional
        Default :func:`vibiso.analysis.response.model_frequencies`, kept
        inside a measured foundation's table.
    inputs : str or mapping of str to complex, optional
        A unit load label (``"machine.Fz"``) or a load case, as for
        :func:`vibiso.analysis.response.transmitted_forces`, whose default
        it shares: the model's loads together.
    method : {"auto", "direct", "modal", "complex-modal", "condensed", "sparse"}
        The solver path for the machine on a rigid ground.

    Returns
    -------
    FoundationResponse
    """
    plan = plan_for(system, plan)
    foundation = model_foundation(system, foundation)
    if frequencies_hz is None:
        frequencies_hz = foundation_frequencies(system, foundation, plan=plan)
    inputs = default_excitation(system, combined=True)["model loads"] if inputs is None else inputs
    excitation = excitation_of(inputs)
    load = combined_load(system, excitation)
    att = attachments(system, foundation)
    freq = frequency_grid(frequencies_hz)
    if np.any(freq == 0):
        check_static(system, freq)
    omega = angular(freq)
    recept = receptance_at(foundation, freq)
    body, ground = interface_maps(system, foundation)
    ground = ground.astype(complex)  # matmul of mixed real and complex stacks skips BLAS
    types = mount_types(att.isolators)
    ndof, nc, ng = system.ndof, foundation.size, len(att.isolators)
    primal = _primal(system, freq, body, method, plan)
    if primal is not None:
        return _foundation_primal(system, foundation, att, freq, excitation, load, recept,
                                  body, ground, types, primal, plan)
    f = np.empty((len(freq), nc), dtype=complex)
    on_bodies = np.empty((len(freq), ndof, 1), dtype=complex)
    chunk = max(1, CHUNK_ENTRIES // ((ndof + 6 * ng) * (1 + nc) + nc * 6 * ng))
    for start in range(0, len(freq), chunk):
        part = slice(start, start + chunk)
        nf = len(freq[part])
        z_e = np.swapaxes(type_stiffness(types.representatives, omega[part])[types.type_of],
                          0, 1)                                   # (nf, ng, 6, 6)
        z_g = (z_e @ ground.reshape(ng, 6, nc)).reshape(nf, 6 * ng, nc)   # Z_e G
        g_z = (np.swapaxes(ground.reshape(ng, 6, nc), 1, 2) @ z_e)       # G^T Z_e, by isolator
        g_z = g_z.transpose(0, 2, 1, 3).reshape(nf, nc, 6 * ng)
        # the loads F, and L^T Z_e G: the forces on the bodies of a unit ground motion
        loads = np.empty((nf, ndof, 1 + nc), dtype=complex)
        loads[:, :, 0] = load
        loads[:, :, 1:] = np.asarray(body.T @ z_g.transpose(1, 0, 2).reshape(6 * ng, -1)
                                     ).reshape(ndof, nf, nc).transpose(1, 0, 2)
        with warnings.catch_warnings():
            if start:  # one warning per analysis about frequency tables, not per solve
                warnings.simplefilter("ignore", FrequencyTableWarning)
            values, _ = solve(system, freq[part], loads, body, method, plan=plan)
        _check_finite(values, freq[part])
        # values: L H F and L H L^T Z_e G, so that
        #   Y = G^T Z_e G - G^T Z_e L H L^T Z_e G,   f_0 = -G^T Z_e L H F
        # (a stack times one matrix is one product on the flattened stack: BLAS, not a loop)
        y = (g_z.reshape(-1, 6 * ng) @ ground).reshape(nf, nc, nc) - g_z @ values[:, :, 1:]
        f0 = -(g_z @ values[:, :, :1])[..., 0]
        try:
            f[part] = np.linalg.solve(np.eye(nc) + y @ recept[part], f0[..., None])[..., 0]
        except np.linalg.LinAlgError:
            raise AnalysisError("the coupled system is singular at some frequency (a motion "
                                "that meets no spring, or an undamped natural frequency of the "
                                "machine on the foundation)") from None
        u = (recept[part] @ f[part][..., None])[..., 0]
        pushed = (z_g @ u[..., None])[..., 0]                     # Z_e G u
        on_bodies[part, :, 0] = load - np.asarray(body.T @ pushed.T).T
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrequencyTableWarning)
        motion, chosen = solve(system, freq, on_bodies,
                               scipy.sparse.identity(ndof, format="csr"), method, plan=plan)
    q = motion[..., 0]
    return _response(system, foundation, att, freq, recept, f, q, load, excitation, chosen)


def _primal(system, freq, body, method, plan):
    """The DOFs at which the foundation's stiffness is added to the condensed solve, or
    None where the dual form is used (another path, or a grounded intermediate mass)."""
    if method not in ("auto", "condensed") \
            or choose_method(system, freq, nin=1, plan=plan) != "condensed":
        return None
    dofs = np.unique(body.indices) if scipy.sparse.issparse(body) else \
        np.flatnonzero(np.any(body, axis=0))
    if not len(dofs) or outer_positions(system, dofs, plan=plan) is None:
        return None
    return dofs


def _foundation_primal(system, foundation, att, freq, excitation, load, recept, body, ground,
                       types, dofs, plan):
    """The primal (Schur) form: the foundation seen through the grounded isolators is the
    dynamic stiffness ``-L^T Z_e G R_f (I + S R_f)^-1 G^T Z_e L`` at the bodies' DOFs they
    join (``S = G^T Z_e G``), added inside the one solve, which then has one load column
    instead of one per interface DOF.  No inverse of ``R_f`` is formed, so rigid
    directions and low-rank receptances are allowed, as in the dual form.  Then
    ``f = -(I + S R_f)^-1 G^T Z_e L q`` and ``u = R_f f``."""
    omega = angular(freq)
    nc, ng, k, kp = foundation.size, len(att.isolators), len(dofs), foundation.dofs
    npoints = nc // kp
    incidence = np.zeros((npoints, ng), dtype=complex)  # 1 where isolator j is on a point
    incidence[att.point_index, np.arange(ng)] = 1.0
    # each isolator's blocks: G_j (6, kp) at its own point, L_j (6, k) at the DOFs
    columns = kp * att.point_index[:, None] + np.arange(kp)          # (ng, kp)
    g_j = np.take_along_axis(ground.reshape(ng, 6, nc), columns[:, None, :], axis=2)
    l_j = np.asarray(body[:, dofs].toarray() if scipy.sparse.issparse(body)
                     else body[:, dofs]).reshape(ng, 6, k).astype(complex)
    added = np.empty((len(freq), k, k), dtype=complex)
    solved = np.empty((len(freq), nc, k), dtype=complex)             # (I + S R_f)^-1 C
    chunk = max(1, CHUNK_ENTRIES // (ng * (36 + 6 * kp + 2 * kp * k) + nc * (nc + 2 * k)))
    for start in range(0, len(freq), chunk):
        part = slice(start, start + chunk)
        nf = len(freq[part])
        z_e = np.swapaxes(type_stiffness(types.representatives, omega[part])[types.type_of],
                          0, 1)                                       # (nf, ng, 6, 6)
        z_g = z_e @ g_j                                               # Z_e G, by isolator
        # the isolators' blocks summed into their points' (one product with the incidence
        # matrix); S = G^T Z_e G is block-diagonal by point: (nf, npoints, kp, kp)
        s_j = np.swapaxes(g_j, 1, 2) @ z_g                            # (nf, ng, kp, kp)
        c_j = np.swapaxes(z_g, 2, 3) @ l_j                            # (nf, ng, kp, k)
        d_j = np.swapaxes(l_j, 1, 2) @ z_g                            # (nf, ng, k, kp)
        s_points = (incidence @ s_j.reshape(nf, ng, -1)).reshape(nf, npoints, kp, kp)
        c = (incidence @ c_j.reshape(nf, ng, -1)).reshape(nf, nc, k)  # G^T Z_e L
        d = (incidence @ np.swapaxes(d_j, 2, 3).reshape(nf, ng, -1)
             ).reshape(nf, nc, k).swapaxes(1, 2)                      # L^T Z_e G
        # S R_f one point's rows at a time (a block-diagonal S: no nc^3 product)
        coupling = (s_points @ recept[part].reshape(nf, npoints, kp, nc)).reshape(nf, nc, nc)
        coupling[:, np.arange(nc), np.arange(nc)] += 1.0              # I + S R_f
        try:
            x = np.linalg.solve(coupling, c)
        except np.linalg.LinAlgError:
            raise AnalysisError("the coupled system is singular at some frequency (a motion "
                                "that meets no spring, or an undamped natural frequency of the "
                                "machine on the foundation)") from None
        solved[part] = x
        added[part] = -(d @ (recept[part] @ x))
    motion, chosen = solve(system, freq, load[:, None],
                           scipy.sparse.identity(system.ndof, format="csr"), "condensed",
                           added=(dofs, added), plan=plan)
    q = motion[..., 0]
    _check_finite(motion, freq)
    f = -(solved @ q[:, dofs, None])[..., 0]      # -(I + S R_f)^-1 G^T Z_e L q
    return _response(system, foundation, att, freq, recept, f, q, load, excitation, chosen)


def _response(system, foundation, att, freq, recept, f, q, load, excitation, method
              ) -> FoundationResponse:
    """The result from the interface forces ``f`` and the bodies' motion ``q``, the same
    for the primal and the dual coupling."""
    u = np.einsum("fab,fb->fa", recept, f)
    shape = (len(freq), len(foundation.points), foundation.dofs)
    return FoundationResponse.from_parts(
        frequencies_hz=freq, points=foundation.points, positions=att.positions,
        point_dofs=POINT_DOFS[foundation.dofs], forces=f.reshape(shape),
        displacements_at_points=u.reshape(shape), dof_labels=system.dof_labels,
        displacements=q, input_power=input_power(load, q, angular(freq)),
        excitation=excitation, method=method)


def _check_finite(values, freq):
    if not np.all(np.isfinite(values)):
        bad = freq[~np.isfinite(values).all(axis=(1, 2))]
        raise AnalysisError(f"the machine on a rigid ground has no finite response at "
                            f"{bad[0]:g} Hz (an undamped natural frequency): the coupling "
                            "through the interface needs it; move the frequency or add "
                            "damping")
