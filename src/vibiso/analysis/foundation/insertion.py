"""Insertion loss: the mounting against the machine bolted down without it.

On a flexible foundation (:func:`insertion_loss`) the reference is
:func:`bolted_response`, the machine bolted directly to the same foundation
at the same points, and the measure the power into the foundation (or its
velocity, or the force on it).  On a rigid foundation no power flows and
nothing moves, so :func:`rigid_insertion_loss` compares the resultant force
(or moment) instead: a bolted machine passes the applied load's resultant.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...engine.plan import Plan, plan_for
from ...engine.solvers import solve
from ...errors import AnalysisError, did_you_mean
from ...model.foundation import POINT_DOFS, Foundation
from ...model.geometry import point_transfer
from ...model.labels import LOAD_NAMES, split_label
from ...model.system import RigidBody, System
from ...model.units import angular
from ..response import (
    default_excitation,
    frequency_grid,
    load_resultant,
    model_frequencies,
    transmitted_forces,
)
from .base import receptance_at
from .coupling import FoundationResponse, foundation_response
from .interface import (
    attachments,
    combined_load,
    excitation_of,
    foundation_frequencies,
    input_power,
    model_foundation,
)

__all__ = ["InsertionLoss", "bolted_response", "insertion_loss", "rigid_insertion_loss",
           "min_norm_solve", "RANK_TOLERANCE"]

#: Singular values below this fraction of the largest are taken as zero by
#: :func:`min_norm_solve`: the directions of statically indeterminate forces.
RANK_TOLERANCE = 1e-9
#: Largest relative residual of a consistent system in :func:`min_norm_solve`.
RESIDUAL_TOLERANCE = 1e-6


@dataclass(frozen=True, eq=False)
class InsertionLoss:
    """How much the mounting reduces a quantity against a rigidly mounted machine.

    Attributes
    ----------
    frequencies_hz : (nfreq,) ndarray
    values_db : (nfreq,) ndarray
        ``10 log10(reference / isolated)`` of the squared (or power) measure:
        positive when the isolators help.
    measure : str
        What is compared (see :func:`insertion_loss`, :func:`rigid_insertion_loss`).
    reference, isolated : (nfreq,) ndarray
        The measure without and with the mounting (W, or squared magnitudes).
    method : str
        The solver path of the mounted machine (:mod:`vibiso.engine.solvers`).
    """

    frequencies_hz: NDArray[np.float64]
    values_db: NDArray[np.float64]
    measure: str
    reference: NDArray[np.float64]
    isolated: NDArray[np.float64]
    method: str


def _loaded_body(system: System, excitation: dict[str, complex], body: str | None) -> str:
    loaded = {split_label(label)[0] for label in excitation}
    if body is None:
        if len(loaded) != 1:
            raise AnalysisError(f"the loads act on {len(loaded)} bodies "
                                f"({', '.join(sorted(loaded))}); name the body that is "
                                "bolted to the foundation")
        body = loaded.pop()
    if body not in system.body_index:
        raise AnalysisError(f'unknown body "{body}"{did_you_mean(body, system.body_index)}')
    others = loaded - {body}
    if others:
        raise AnalysisError(f"loads on {', '.join(sorted(others))} have nowhere to go when "
                            f'only "{body}" is bolted to the foundation')
    return body


def min_norm_solve(matrix: NDArray[np.complex128], rhs: NDArray[np.complex128],
                   what: str) -> NDArray[np.complex128]:
    """``(nfreq, n)``: the smallest ``x`` with ``matrix @ x = rhs`` at each frequency.

    Singular values below :data:`RANK_TOLERANCE` of the largest are dropped:
    their directions are undetermined by the equations (statically
    indeterminate forces), and the minimum-norm solution takes none of them.
    If what is left does not solve the equations (relative residual above
    :data:`RESIDUAL_TOLERANCE`) they are truly singular: an
    :class:`~vibiso.errors.AnalysisError` saying ``what``.

    Parameters
    ----------
    matrix : (nfreq, m, n) complex ndarray
    rhs : (nfreq, m) complex ndarray
    what : str
        The message for singular equations.
    """
    u, s, vh = np.linalg.svd(matrix, full_matrices=False)
    keep = s > RANK_TOLERANCE * s[:, :1]
    inverse = np.divide(1.0, s, out=np.zeros_like(s), where=keep)
    x = np.einsum("fji,fj,fkj,fk->fi", vh.conj(), inverse, u.conj(), rhs)
    residual = np.linalg.norm(np.einsum("fij,fj->fi", matrix, x) - rhs, axis=1)
    if np.any(residual > RESIDUAL_TOLERANCE * np.maximum(np.linalg.norm(rhs, axis=1), 1e-300)):
        raise AnalysisError(what)
    return x


_SINGULAR = ("the bolted machine's equations are singular: its motion meets no stiffness of "
             "the foundation in some direction")


def bolted_response(system: System, foundation: Foundation, frequencies_hz: ArrayLike,
                    inputs: str | Mapping[str, complex], *, body: str | None = None,
                    method: str = "auto") -> FoundationResponse:
    """The machine bolted directly to the foundation, without the mounting.

    The body ``body`` (default: the one body the loads act on) is joined
    rigidly to the foundation at every attachment point; the other bodies
    (a raft, intermediate masses) and all isolators are removed.  Its CoG
    motion ``q`` moves each point by ``u = T q``
    (:func:`~vibiso.model.geometry.point_transfer`) and ``u = R_f f``.  With
    ``H = (-w^2 M)^-1`` the free body's receptance, solved by
    :func:`vibiso.engine.solvers.solve` for the load ``F`` and the point
    forces ``T^T``::

        (R_f + T H T^T) f = T H F,   q = H (F - T^T f)

    and at 0 Hz the statics ``T^T f = F``, ``T q = R_f f``.  Neither inverts
    ``R_f``.  Both are solved by :func:`min_norm_solve`: where the forces are
    statically indeterminate (a rigid direction of the foundation, more
    constraints than the machine has DOFs, or a receptance of low rank such
    as a rigid block on springs measured at several points) the smallest set
    is given.  Those self-balanced parts do no work and move nothing, so the
    motion and the power are unique.  On a wholly rigid foundation see
    :func:`rigid_insertion_loss`.

    Returns
    -------
    FoundationResponse
        Its ``dof_labels`` are the bolted body's only.
    """
    excitation = excitation_of(inputs)
    load = combined_load(system, excitation)
    name = _loaded_body(system, excitation, body)
    positions = attachments(system, foundation).positions
    n = system.body_index[name]
    machine = system.bodies[n]
    freq = frequency_grid(frequencies_hz)
    omega = angular(freq)
    recept = receptance_at(foundation, freq)
    k, nc = foundation.dofs, foundation.size
    transfer = np.vstack([point_transfer(p - machine.cog)[:k] for p in positions])
    applied = load[6 * n:6 * n + 6]
    q = np.zeros((len(freq), 6), dtype=complex)
    f = np.zeros((len(freq), nc), dtype=complex)
    chosen = method
    moving = freq > 0
    if moving.any():
        alone = System((RigidBody(machine.name, machine.mass, machine.inertia,
                                  cog=machine.cog),), ())
        values, chosen = solve(alone, freq[moving], np.column_stack([applied, transfer.T]),
                               np.vstack([np.eye(6), transfer]), method)
        f[moving] = min_norm_solve(recept[moving] + values[:, 6:, 1:], values[:, 6:, 0],
                                   _SINGULAR)
        q[moving] = values[:, :6, 0] - np.einsum("fab,fb->fa", values[:, :6, 1:], f[moving])
    if not moving.all():
        static = np.zeros((nc + 6, nc + 6), dtype=complex)
        static[:6, 6:] = transfer.T
        static[6:, :6] = transfer
        matrices = np.repeat(static[None], (~moving).sum(), axis=0)
        matrices[:, 6:, 6:] = -recept[~moving]
        rhs = np.broadcast_to(np.concatenate([applied, np.zeros(nc)]), matrices.shape[:2])
        x = min_norm_solve(matrices, rhs, _SINGULAR)
        q[~moving], f[~moving] = x[:, :6], x[:, 6:]
    u = np.einsum("fab,fb->fa", recept, f)
    if np.linalg.matrix_rank(transfer) == 6:
        # the points fix the machine's motion, u = T q: exactly still where they are
        q = u @ np.linalg.pinv(transfer).T
    shape = (len(freq), len(foundation.points), k)
    return FoundationResponse.from_parts(
        frequencies_hz=freq, points=foundation.points, positions=positions,
        point_dofs=POINT_DOFS[k], forces=f.reshape(shape),
        displacements_at_points=u.reshape(shape),
        dof_labels=system.dof_labels[6 * n:6 * n + 6], displacements=q,
        input_power=input_power(applied, q, omega), excitation=excitation, method=chosen)


_MEASURES = ("power", "velocity", "force")


def _measure(response: FoundationResponse, measure: str) -> NDArray[np.float64]:
    if measure == "power":
        power = response.total_power
        scale = 0.5 * (np.abs(response.forces) * np.abs(response.velocities)).sum(axis=(1, 2))
        if np.any(power <= 1e-9 * scale):
            raise AnalysisError("the foundation absorbs no power at some frequency (it has no "
                                'loss): compare measure="velocity" or "force" instead')
        return power
    values = response.velocities if measure == "velocity" else response.forces
    return (np.abs(values) ** 2).sum(axis=(1, 2))


def insertion_loss(system: System, foundation: Foundation | None = None,
                   frequencies_hz: ArrayLike | None = None,
                   inputs: str | Mapping[str, complex] | None = None, *, measure: str = "power",
                   body: str | None = None, method: str = "auto",
                   plan: Plan | None = None) -> InsertionLoss:
    """Insertion loss of the mounting on a flexible foundation, dB.

    The reference is :func:`bolted_response`: the machine bolted directly to
    the same foundation at the same points.

    Parameters
    ----------
    system, foundation, frequencies_hz, inputs
        As for :func:`foundation_response`, defaults included.
    measure : {"power", "velocity", "force"}
        ``"power"``: ``10 log10(P_bolted / P_isolated)`` of the total power
        into the foundation; ``"velocity"`` and ``"force"``: ``10 log10`` of
        the ratio of the sums over points and DOFs of ``|v|^2`` or ``|F|^2``.
    body : str, optional
        The body bolted down (default: the one the loads act on).
    method : {"auto", "direct", "modal", "complex-modal", "condensed", "sparse"}
        The solver path for the mounted machine (:func:`foundation_response`).
    """
    plan = plan_for(system, plan)
    if measure not in _MEASURES:
        raise AnalysisError(f'unknown measure "{measure}"{did_you_mean(measure, _MEASURES)}; '
                            f"use one of {', '.join(_MEASURES)}")
    foundation = model_foundation(system, foundation)
    frequencies_hz = (foundation_frequencies(system, foundation, plan=plan)
                      if frequencies_hz is None else frequencies_hz)
    inputs = default_excitation(system, combined=True)["model loads"] if inputs is None else inputs
    mounted = foundation_response(system, foundation, frequencies_hz, inputs, method=method,
                                  plan=plan)
    isolated = _measure(mounted, measure)
    reference = _measure(bolted_response(system, foundation, frequencies_hz, inputs, body=body),
                         measure)
    return InsertionLoss(frequencies_hz=frequency_grid(frequencies_hz),
                         values_db=10 * np.log10(reference / isolated), measure=measure,
                         reference=reference, isolated=isolated, method=mounted.method)


def rigid_insertion_loss(system: System, frequencies_hz: ArrayLike | None = None,
                         inputs: str | Mapping[str, complex] | None = None, *,
                         measure: str = "force",
                         about: ArrayLike = (0.0, 0.0, 0.0),
                         method: str = "auto", plan: Plan | None = None) -> InsertionLoss:
    """Insertion loss of the mounting on a rigid foundation, in terms of force, dB.

    On a rigid foundation nothing moves and no power flows into it.  A
    machine bolted to it does not move either, so the foundation takes the
    applied load's resultant whatever the frequency; with the isolators it
    takes the resultant of the transmitted forces.  The insertion loss is
    ``20 log10(|R_rigid| / |R_isolated|)`` of that resultant.

    Parameters
    ----------
    system, frequencies_hz, inputs
        As for :func:`vibiso.analysis.response.transmitted_forces`, defaults included.
    measure : {"force", "moment"} or a component ``"Fx"`` ... ``"Mz"``
        ``"force"``: the magnitude of the resultant force vector;
        ``"moment"``: of the resultant moment about ``about``.
    about : (3,) array_like
        The reference point of the moments.
    method : {"auto", "direct", "modal", "complex-modal", "condensed", "sparse"}
        The solver path of the transmitted forces.
    """
    plan = plan_for(system, plan)
    choices = ("force", "moment", *LOAD_NAMES)
    if measure not in choices:
        raise AnalysisError(f'unknown measure "{measure}"{did_you_mean(measure, choices)}; '
                            f"use one of {', '.join(choices)}")
    if frequencies_hz is None:
        frequencies_hz = model_frequencies(system, plan=plan)
    inputs = default_excitation(system, combined=True)["model loads"] if inputs is None else inputs
    excitation = excitation_of(inputs)
    if measure in ("force", "moment"):
        rows = slice(0, 3) if measure == "force" else slice(3, 6)
    else:
        rows = slice(LOAD_NAMES.index(measure), LOAD_NAMES.index(measure) + 1)
    rigid = load_resultant(system, combined_load(system, excitation), about)[rows]
    reference_value = float((np.abs(rigid) ** 2).sum())
    if reference_value == 0:
        raise AnalysisError(f'the load has no resultant {measure}: a machine bolted down passes '
                            f"none, and the insertion loss of that {measure} is undefined")
    forces = transmitted_forces(system, frequencies_hz, excitation, method=method, plan=plan)
    isolated = forces.resultant(about)[:, rows]
    isolated_value = (np.abs(isolated) ** 2).sum(axis=1)
    reference = np.full(isolated_value.shape, reference_value)
    with np.errstate(divide="ignore"):
        values = 10 * np.log10(reference / isolated_value)
    return InsertionLoss(frequencies_hz=frequency_grid(frequencies_hz), values_db=values,
                         measure=measure, reference=reference, isolated=isolated_value,
                         method=forces.method)
