"""Transient response to a shock of the rigid foundation: exact recurrences in time.

The foundation moves rigidly with acceleration ``a_g(t) e``: ``e`` a 6-vector
(translations, rotations) about the point ``about``, ``a_g`` a pulse or a
record.  A rigid motion of everything with the foundation deflects no
isolator (the base-motion load ``-G^T K_e G_g u_g`` of
:mod:`vibiso.analysis.base_motion` is then ``K r u_g``), so the motion
``z`` *relative* to the foundation obeys

    M z'' + C z' + K z = -M r a_g(t),

``r`` the foundation's unit rigid motion carried to each body's CoG
(:func:`vibiso.model.geometry.point_transfer`).  Between the samples of the
time grid ``a_g`` is linear, and for such an input the response is exact at
every step (the ramp-invariant, or first-order-hold, state transition,
computed once by :func:`scipy.linalg.expm`):

* ``"modal"``: per mode ``y'' + d y' + w^2 y = Gamma a_g`` with the modes of
  :func:`vibiso.engine.modes.solve_modes`, when the damping is classical
  (diagonal in the modes).  On a model too large for a dense eigen-solution
  the lowest modes are used and the rest added quasi-statically (the
  static correction ``(K^-1 - Phi W^-2 Phi^T) p a_g``);
* ``"direct"``: the full state ``[z, z']`` (any damping), up to
  :data:`DIRECT_LIMIT` DOFs.

Damping: viscous damping as it is.  A loss factor (hysteretic damping,
``K (1 + i eta)``) has no meaning in time; each mode gets the viscous
damping that dissipates the same energy per cycle at its own frequency,
``Phi^T H Phi`` scaled by ``1 / sqrt(w_j w_k)`` (``H = sum(eta_i K_i)``), so
that a uniform ``eta`` gives every mode ``zeta = eta / 2``; an isolator's
force then has the part ``-eta K d~``, ``d~`` its deflection with each mode's
velocity divided by its frequency.  Frequency tables are not used (their
static stiffness and the isolator's ``loss_factor`` are).
"""

from __future__ import annotations

import dataclasses
import warnings
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg
from numpy.typing import ArrayLike, NDArray

from ...engine import elements
from ...engine.modes import DENSE_LIMIT, Modes, solve_modes
from ...engine.plan import Plan, plan_for
from ...errors import AnalysisError, ShockBasisWarning, did_you_mean
from ...model import coerce
from ...model.geometry import point_transfer
from ...model.pulses import Pulse, Record
from ...model.shock import foundation_direction
from ...model.units import angular
from ..base_motion import BaseMotion
from .result import ShockResponse

if TYPE_CHECKING:
    from ...model.system import System

__all__ = ["shock_response", "shock_grid", "SHOCK_METHODS",
           "RESIDUAL_PERIODS", "STEPS_PER_PERIOD", "BASIS_FACTOR", "BASIS_MODES", "PULSE_STEPS",
           "MAX_STEPS", "DIRECT_LIMIT", "CLASSICAL_TOLERANCE"]

#: The integrators :func:`shock_response` can run.
SHOCK_METHODS = ("auto", "modal", "direct")
#: By default the run lasts the excitation plus this many periods of the lowest
#: elastic mode, so that the residual (free) response reaches its peaks.
RESIDUAL_PERIODS = 3.0
#: By default the time step resolves the highest mode with this many steps a period
#: (a peak between two samples is then missed by at most 0.3 % in that mode).
STEPS_PER_PERIOD = 40
#: ... and the shortest part of a pulse (its duration, rise, fall) with this many.
PULSE_STEPS = 100
#: A run longer than this many steps is refused (give a larger time step).
MAX_STEPS = 2_000_000
#: The direct integrator's largest model (its state is 2 ndof).
DIRECT_LIMIT = 600
#: On a model beyond the dense eigen-solver's limit the modal basis holds the modes up
#: to this many times the inverse of the pulse's shortest part (its spectrum is small
#: beyond); the modes above respond quasi-statically (the static correction).
BASIS_FACTOR = 5.0
#: ... but at most this many of them by default (more would take the sparse
#: eigensolver minutes); a ShockBasisWarning says when that stops short.
BASIS_MODES = 200
#: Damping is classical when the modal damping matrix's off-diagonal entries are
#: below this fraction of its largest entry.
CLASSICAL_TOLERANCE = 1e-8


def shock_grid(excitation: Pulse | Record, frequencies_hz: ArrayLike, *,
               end_s: float | None = None,
               time_step_s: float | None = None) -> NDArray[np.float64]:
    """``(ntimes,)`` the default (or given) uniform time grid of a shock run, from 0.

    The run lasts from 0 to ``end_s``, default the excitation's end plus
    :data:`RESIDUAL_PERIODS` periods of the lowest non-zero frequency; the
    step is ``time_step_s``, default the smaller of the highest frequency's
    period over :data:`STEPS_PER_PERIOD` and the pulse's shortest part over
    :data:`PULSE_STEPS` (a record: its own shortest sample interval, divided
    so that its samples lie on the grid).
    """
    f = np.asarray(frequencies_hz, dtype=float)
    elastic = f[f > 0]
    if end_s is None:
        low = elastic.min() if elastic.size else 1.0 / max(excitation.end_s, 1e-300)
        end = excitation.end_s + RESIDUAL_PERIODS / low
    else:
        end = coerce.as_scalar(end_s, "end_s", minimum=0.0, strict=True)
    if time_step_s is None:
        step = 1.0 / (STEPS_PER_PERIOD * elastic.max()) if elastic.size else np.inf
        if isinstance(excitation, Record):
            own = excitation.time_step_s
            step = own / np.ceil(own / step) if step < own else own
        else:
            step = min(step, _shortest_part(excitation) / PULSE_STEPS)
            # the pulse's end on the grid, so that a jump there is a jump
            step = excitation.duration_s / np.ceil(excitation.duration_s / step - 1e-9)
    else:
        step = coerce.as_scalar(time_step_s, "time_step_s", minimum=0.0, strict=True)
    steps = int(np.ceil(end / step - 1e-9))
    if steps > MAX_STEPS:
        raise AnalysisError(f"{end:g} s in steps of {step:g} s is {steps} steps, more than "
                            f"{MAX_STEPS}; give a larger time_step_s or an earlier end_s")
    return np.arange(max(steps, 1) + 1) * step


def _large_basis(system: System, excitation: Pulse | Record,
                 basis_fmax_hz: float | None, plan: Plan) -> Modes:
    """The modal basis of a model beyond the dense solver (see :func:`shock_response`)."""
    if basis_fmax_hz is not None:
        return solve_modes(system, fmax=coerce.as_scalar(basis_fmax_hz, "basis_fmax_hz",
                                                         minimum=0.0, strict=True),
                           plan=plan)
    wanted = BASIS_FACTOR / _shortest_part(excitation)
    modes = solve_modes(system, n=min(BASIS_MODES, system.ndof), plan=plan)
    keep = modes.frequencies_hz <= wanted
    if keep.all():
        warnings.warn(f"the {len(modes)} lowest modes (the default basis) reach "
                      f"{modes.frequencies_hz[-1]:.4g} Hz, below the {wanted:.4g} Hz the "
                      "pulse asks for: the modes between respond quasi-statically; give "
                      "basis_fmax_hz (or modes=) for a larger basis", ShockBasisWarning,
                      stacklevel=3)
        return modes
    return dataclasses.replace(modes, frequencies_hz=modes.frequencies_hz[keep],
                               shapes=modes.shapes[:, keep],
                               kinetic_energy=modes.kinetic_energy[:, keep],
                               body_energy=modes.body_energy[:, keep],
                               nrigid=min(modes.nrigid, int(keep.sum())))


def _shortest_part(excitation: Pulse | Record) -> float:
    """The pulse's shortest part (duration, rise, fall), s; a record's: 10 samples."""
    if isinstance(excitation, Record):
        return 10 * excitation.time_step_s
    parts = [excitation.duration_s, excitation.rise_s, excitation.fall_s,
             excitation.second_duration_s]
    return min(p for p in parts if p)


def _ramp_transition(F: NDArray[np.float64], g: NDArray[np.float64], h: float):
    """``(A, c0, c1)``: ``x_{n+1} = A x_n + c0 s_n + c1 s_{n+1}`` exactly, for ``x' = F x + g s``
    with ``s`` linear over the step.  ``F`` is ``(..., n, n)``, ``g`` ``(..., n)``."""
    n = F.shape[-1]
    big = np.zeros((*F.shape[:-2], n + 2, n + 2))
    big[..., :n, :n] = F * h
    big[..., :n, n] = g * h
    big[..., n, n + 1] = 1.0
    E = scipy.linalg.expm(big)
    A, hold, ramp = E[..., :n, :n], E[..., :n, n], E[..., :n, n + 1]
    return A, hold - ramp, ramp


def _rigid_motion(system: System, e: NDArray[np.float64], about: NDArray[np.float64]):
    """``(ndof,)`` the foundation's unit rigid motion at each body's CoG."""
    return np.concatenate([point_transfer(b.cog - about) @ e for b in system.bodies])


def _mass_times(system: System, vector: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.concatenate([b.mass_matrix @ vector[6 * n:6 * n + 6]
                           for n, b in enumerate(system.bodies)])


def _foundation_travel(start: NDArray[np.float64], end: NDArray[np.float64],
                       h: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(displacement, velocity)`` of the foundation along its direction, for an
    acceleration linear over each step from ``start[n]`` to ``end[n + 1]`` (exact)."""
    v = np.concatenate([[0.0], np.cumsum(h * (start[:-1] + end[1:]) / 2)])
    du = h * v[:-1] + h * h * (2 * start[:-1] + end[1:]) / 6
    return np.concatenate([[0.0], np.cumsum(du)]), v


def _limits(excitation: Pulse | Record, times: NDArray[np.float64],
            s: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(start, end)``: the acceleration just after and just before each grid time.

    They differ only where a pulse jumps (a sawtooth's drop, a trapezoid without rise
    or fall) at a time on the grid; a jump between grid times is spread over its step.
    """
    start, end = s.copy(), s.copy()
    if isinstance(excitation, Pulse):
        h = times[1] - times[0]
        for t in excitation.breakpoints_s:
            k = int(np.rint(t / h))
            if 0 <= k < len(times) and abs(times[k] - t) <= 1e-9 * h:
                eps = 1e-12 * max(excitation.end_s, h)
                start[k], end[k] = excitation.acceleration_at([t + eps, t - eps])
    return start, end


def _modal_recurrence(omega, d, gamma, beta_k, beta_c, start, end, h):
    """``(y, y')`` each ``(ntimes, nmodes)``: each mode's exact response from rest.

    Per mode ``y'' + d y' + w^2 y = gamma a - beta_k u - beta_c u'``, ``u`` the
    foundation's travel (``u'' = a``); without ``beta`` the state is ``[y, y']``.
    """
    nm = len(omega)
    coupled = bool(np.any(beta_k) or np.any(beta_c))
    ns = 4 if coupled else 2
    F = np.zeros((nm, ns, ns))
    F[:, 0, 1] = 1.0
    F[:, 1, 0] = -omega ** 2
    F[:, 1, 1] = -d
    g = np.zeros((nm, ns))
    g[:, 1] = gamma
    if coupled:
        F[:, 1, 2], F[:, 1, 3], F[:, 2, 3] = -beta_k, -beta_c, 1.0
        g[:, 3] = 1.0
    A, c0, c1 = _ramp_transition(F, g, h)
    y, v = np.zeros((len(start), nm)), np.zeros((len(start), nm))
    if coupled:
        x = np.zeros((nm, ns))
        for n in range(len(start) - 1):
            x = np.einsum("mij,mj->mi", A, x) + c0 * start[n] + c1 * end[n + 1]
            y[n + 1], v[n + 1] = x[:, 0], x[:, 1]
        return y, v
    u1 = np.outer(start[:-1], c0[:, 0]) + np.outer(end[1:], c1[:, 0])
    u2 = np.outer(start[:-1], c0[:, 1]) + np.outer(end[1:], c1[:, 1])
    a11, a12, a21, a22 = A[:, 0, 0], A[:, 0, 1], A[:, 1, 0], A[:, 1, 1]
    yn, vn = y[0], v[0]
    for n in range(len(start) - 1):
        yn, vn = a11 * yn + a12 * vn + u1[n], a21 * yn + a22 * vn + u2[n]
        y[n + 1], v[n + 1] = yn, vn
    return y, v


def _direct_recurrence(F, g, start, end, h):
    """``(ntimes, nstate)`` the exact state history from rest."""
    A, c0, c1 = _ramp_transition(F, g, h)
    inputs = np.outer(start[:-1], c0) + np.outer(end[1:], c1)
    x = np.zeros((len(start), len(g)))
    At = np.ascontiguousarray(A.T)
    for n in range(len(start) - 1):
        x[n + 1] = x[n] @ At + inputs[n]
    return x


def shock_response(system: System, excitation: Pulse | Record,
                   direction: str | ArrayLike = "z", *,
                   about: ArrayLike = (0.0, 0.0, 0.0), end_s: float | None = None,
                   time_step_s: float | None = None, method: str = "auto",
                   basis_fmax_hz: float | None = None, modes: Modes | None = None,
                   name: str = "", plan: Plan | None = None) -> ShockResponse:
    """Time response of ``system`` to a shock of its rigid foundation.

    Parameters
    ----------
    system : System
    excitation : Pulse or Record
        The foundation's acceleration against time (m/s^2).
    direction : str or (3,) or (6,) array_like
        See :func:`~vibiso.model.shock.foundation_direction`; default ``"z"``.
    about : (3,) array_like
        The point a 6-DOF ``direction``'s rotations are about, m.
    end_s : float, optional
        When the run ends (it starts at 0), s, > 0; default the excitation's end plus
        :data:`RESIDUAL_PERIODS` periods of the lowest mode.
    time_step_s : float, optional
        s, > 0; default from the highest mode and the pulse (:func:`shock_grid`).
    method : {"auto", "modal", "direct"}
        ``"auto"``: modal when the damping is classical, else direct.
    basis_fmax_hz : float, optional
        Only for a model beyond the dense eigen-solver's limit
        (:data:`~vibiso.engine.modes.DENSE_LIMIT` DOFs): the modal basis holds
        the modes up to this frequency, the rest are added quasi-statically;
        default :data:`BASIS_FACTOR` over the pulse's shortest part (a
        record's: 0.1 / its sample interval), but at most the lowest
        :data:`BASIS_MODES` (with a :class:`~vibiso.errors.ShockBasisWarning`
        when they stop below it).
    modes : Modes, optional
        The modes of ``system`` (:func:`~vibiso.engine.modes.solve_modes`),
        if already solved for: all of them, or the lowest (with the static
        correction for the rest); by default they are solved for here.
    name : str
        The case's name, for labels.

    Returns
    -------
    ShockResponse
        Its ``method`` says which integrator ran and ``damping`` how the
        damping was taken.
    """
    plan = plan_for(system, plan)
    if not isinstance(excitation, (Pulse, Record)):
        raise AnalysisError(f"expected a Pulse or a Record as the excitation, got "
                            f"{type(excitation).__name__}")
    if method not in SHOCK_METHODS:
        raise AnalysisError(f"unknown method {method!r}{did_you_mean(str(method), SHOCK_METHODS)}"
                            f"; methods are {', '.join(SHOCK_METHODS)}")
    e = foundation_direction(direction)
    about = coerce.as_vector(about, "about")
    if not any(iso.grounded for iso in system.isolators):
        raise AnalysisError('the model has no isolator to the ground (body_b = "ground"): a '
                            "shock of the foundation does not reach it")
    if modes is not None:
        if not isinstance(modes, Modes) or modes.dof_labels != system.dof_labels:
            raise AnalysisError("modes: expected the Modes of this system (solve_modes(system))")
    elif system.ndof > DENSE_LIMIT:
        modes = _large_basis(system, excitation, basis_fmax_hz, plan)
    else:
        modes = solve_modes(system, plan=plan)
    phi, omega = modes.shapes, angular(modes.frequencies_hz)
    complete = phi.shape[1] == system.ndof
    mats = plan.matrices if system.ndof <= DENSE_LIMIT else plan.sparse
    inv_root = np.where(omega > 0, 1 / np.sqrt(np.where(omega > 0, omega, 1.0)), 0.0)
    hysteretic = inv_root[:, None] * (phi.T @ (mats.structural @ phi)) * inv_root[None, :]
    D = phi.T @ (mats.damping @ phi) + hysteretic
    off = D - np.diag(np.diag(D))
    classical = not np.any(off) or np.abs(off).max() <= CLASSICAL_TOLERANCE * np.abs(D).max()
    if method == "auto":
        method = "modal" if classical else "direct"
    if method == "modal" and not classical:
        raise AnalysisError("the damping is not classical (not diagonal in the modes: viscous "
                            "dampers or loss factors that differ between isolators); the modal "
                            'recurrence would drop the coupling: use method="direct"')
    if method == "direct" and (not complete or system.ndof > DIRECT_LIMIT):
        raise AnalysisError(f"the direct integrator takes at most {DIRECT_LIMIT} DOFs; this "
                            f"model has {system.ndof}" + ("" if classical else
                                                          " and its damping is not classical"))
    times = shock_grid(excitation, modes.frequencies_hz, end_s=end_s,
                       time_step_s=time_step_s)
    h = float(times[1] - times[0])
    s = excitation.acceleration_at(times)
    start, end = _limits(excitation, times, s)
    r = _rigid_motion(system, e, about)
    strain = _rigid_strain(system, r, e, about)        # (nisolators, 6) per unit travel
    G = elements.deflection_map(system, system.isolators)
    stiff = np.array([iso.stiffness for iso in system.isolators])
    visc = np.array([iso.damping for iso in system.isolators])
    # the loads of the strain the rigid motion leaves: per unit travel and its rate
    b_k = np.asarray(G.T @ np.einsum("eij,ej->ei", stiff, strain).ravel())
    b_c = np.asarray(G.T @ np.einsum("eij,ej->ei", visc, strain).ravel())
    load = -_mass_times(system, r)             # per unit a_g
    travel, speed = _foundation_travel(start, end, h)
    if method == "modal":
        gamma, beta_k, beta_c = phi.T @ load, phi.T @ b_k, phi.T @ b_c
        y, v = _modal_recurrence(omega, np.diag(D).copy(), gamma, beta_k, beta_c, start, end, h)
        z, zdot = y @ phi.T, v @ phi.T
        acc = (-(v * np.diag(D)) - y * omega ** 2 - np.outer(travel, beta_k)
               - np.outer(speed, beta_c)) @ phi.T
        label = "modal"
        if not complete:
            # the modes left out respond quasi-statically, and their part of the rigid
            # motion moves with the foundation
            parts = [(vector, history) for vector, history in
                     ((load, s), (-b_k, travel), (-b_c, speed)) if np.any(vector)]
            vectors = np.column_stack([vector for vector, _ in parts])
            static, _ = plan.solve_static(vectors)
            for (vector, history), solved in zip(parts, static.T):
                residual = solved - phi @ ((phi.T @ vector) / omega ** 2)
                z += np.outer(history, residual)
            acc += np.outer(s, r - phi @ (phi.T @ _mass_times(system, r)))
            label = f"modal ({phi.shape[1]} of {system.ndof} modes, static correction)"
    else:
        n = system.ndof
        M = mats.mass
        Minv = np.linalg.inv(M)
        ctot = mats.damping + (M @ phi) @ hysteretic @ (M @ phi).T
        F = np.zeros((2 * n + 2, 2 * n + 2))
        F[:n, n:2 * n] = np.eye(n)
        F[n:2 * n, :n] = -Minv @ mats.stiffness
        F[n:2 * n, n:2 * n] = -Minv @ ctot
        F[n:2 * n, 2 * n] = -Minv @ b_k
        F[n:2 * n, 2 * n + 1] = -Minv @ b_c
        F[2 * n, 2 * n + 1] = 1.0
        g = np.concatenate([np.zeros(n), -r, [0.0, 1.0]])
        x = _direct_recurrence(F, g, start, end, h)
        z, zdot = x[:, :n], x[:, n:2 * n]
        acc = -(z @ mats.stiffness.T + zdot @ ctot.T + np.outer(x[:, 2 * n], b_k)
                + np.outer(x[:, 2 * n + 1], b_c)) @ Minv.T
        v = zdot @ (M @ phi)
        label = "direct"
    deflections, forces = _isolator_histories(system, G, phi, omega, z, zdot, v, strain,
                                              travel, speed)
    points = system.points
    index = system.body_index
    point_disp = np.zeros((len(times), len(points), 3))
    for k, point in enumerate(points):
        b = index[point.body]
        transfer = point_transfer(point.position - system.bodies[b].cog)[:3]
        point_disp[:, k] = z[:, 6 * b:6 * b + 6] @ transfer.T
    limits = [("isolator", iso.name, iso.max_shock_deflection) for iso in system.isolators
              if iso.max_shock_deflection is not None]
    limits += [("point", p.name, p.sway_space) for p in points if p.sway_space is not None]
    return ShockResponse(
        name=name, times_s=times, excitation=s, direction=e, about=about,
        dof_labels=system.dof_labels, relative_displacement=z, relative_velocity=zdot,
        absolute_acceleration=acc,
        foundation_displacement=np.outer(travel, r),
        isolators=tuple(iso.name for iso in system.isolators), deflections=deflections,
        forces=forces, points=tuple(p.name for p in points), point_displacement=point_disp,
        shock_limits=tuple(limits), method=label, damping=_damping_note(system))


def _rigid_strain(system: System, r: NDArray[np.float64], e: NDArray[np.float64],
                  about: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(nisolators, 6)`` each isolator's deflection per unit foundation travel when the
    bodies move rigidly with the foundation.

    Zero for a translation, and for a rotation unless an isolator of the paper's
    formulation has ``point_a`` and ``point_b`` apart (a rotation of the whole then
    strains it).  The ground's motion at ``point_b`` is that of
    :class:`~vibiso.analysis.base_motion.BaseMotion`, carried by the element layer's
    ground map.
    """
    G = elements.deflection_map(system, system.isolators)
    strain = np.asarray(G @ r).reshape(-1, 6)
    at_ground = BaseMotion(acceleration=e, about=about).at_isolators(system).real
    grounded = [n for n, iso in enumerate(system.isolators) if iso.grounded]
    for n, motion in zip(grounded, at_ground):
        strain[n] += elements.ground_map(system.isolators[n]) @ motion
    # what is left of a rigid motion by rounding is no strain
    strain[np.abs(strain) <= 1e-12 * max(np.abs(r).max(), 1e-300)] = 0.0
    return strain


def _isolator_histories(system, G, phi, omega, z, zdot, modal_velocity, strain, travel,
                        speed):
    """``(deflections, forces)`` each ``(ntimes, nisolators, 6)``: local, force on body_a."""
    isolators = system.isolators
    nt, ni = len(z), len(isolators)
    d = np.asarray(G @ z.T).T.reshape(nt, ni, 6)
    if np.any(strain):
        d += travel[:, None, None] * strain[None]
    forces = -np.einsum("eij,nej->nei", np.array([iso.stiffness for iso in isolators]), d)
    if any(np.any(iso.damping) for iso in isolators):
        ddot = np.asarray(G @ zdot.T).T.reshape(nt, ni, 6) + speed[:, None, None] * strain[None]
        forces -= np.einsum("eij,nej->nei", np.array([iso.damping for iso in isolators]), ddot)
    eta = np.array([iso.loss_factor for iso in isolators])
    if np.any(eta):
        inv = np.where(omega > 0, 1 / np.where(omega > 0, omega, 1.0), 0.0)
        lagged = np.asarray(G @ (phi @ (modal_velocity * inv).T)).T.reshape(nt, ni, 6)
        forces -= np.einsum("eij,nej->nei",
                            eta[:, None, None] * np.array([iso.stiffness for iso in isolators]),
                            lagged)
    return d, forces


def _damping_note(system: System) -> str:
    viscous = any(np.any(iso.damping) for iso in system.isolators)
    eta = sorted({iso.loss_factor for iso in system.isolators if iso.loss_factor > 0})
    tabled = any(iso.table is not None for iso in system.isolators)
    parts = []
    if viscous:
        parts.append("viscous damping as given")
    if eta:
        etas = f"{eta[0]:g}" if len(eta) == 1 else f"{eta[0]:g} to {eta[-1]:g}"
        parts.append(f"loss factors ({etas}) as equivalent viscous damping at each mode's "
                     "frequency (zeta = eta / 2 for a uniform eta)")
    if tabled:
        parts.append("frequency tables not used: static stiffness and each isolator's "
                     "loss_factor")
    return "; ".join(parts) if parts else "undamped"
