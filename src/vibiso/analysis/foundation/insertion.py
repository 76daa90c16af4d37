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
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from ...errors import AnalysisError, did_you_mean
from .coupling import (POINT_DOFS, Foundation, FoundationResponse, _attachments,
                         _check_load, _excitation, _power, foundation_response)
from ...model.geometry import point_transfer
from ...model.labels import LOAD_NAMES
from ..response import frequency_grid, load_resultant, transmitted_forces

if TYPE_CHECKING:
    from ...model.system import System

__all__ = ["InsertionLoss", "bolted_response", "insertion_loss", "rigid_insertion_loss"]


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
    """

    frequencies_hz: NDArray[np.float64]
    values_db: NDArray[np.float64]
    measure: str
    reference: NDArray[np.float64]
    isolated: NDArray[np.float64]


def _loaded_body(system: System, excitation: dict[str, complex], body: str | None) -> str:
    loaded = {label.rpartition(".")[0] for label in excitation}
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


def bolted_response(system: System, foundation: Foundation, frequencies_hz: ArrayLike,
                    input: str | Mapping[str, complex],
                    body: str | None = None) -> FoundationResponse:
    """The machine bolted directly to the foundation, without the mounting.

    The body ``body`` (default: the one body the loads act on) is joined
    rigidly to the foundation at every attachment point; the other bodies
    (a raft, intermediate masses) and all isolators are removed.  Its CoG
    motion ``q`` moves each point by ``u = T q`` (:func:`~vibiso.model.geometry.point_transfer`)
    and ``u = R_f f``::

        [[-w^2 M, T^T], [T, -R_f]] [q; f] = [F; 0]

    A direction in which the foundation is rigid (a zero row and column of
    ``R_f``, e.g. an infinite plate in its own plane) constrains the machine
    instead, ``T_r q = 0``; the forces in those directions are statically
    indeterminate when there are more than the machine has DOFs, and the
    smallest set (minimum norm) that balances the machine is given.  They do
    no work.  On a wholly rigid foundation see :func:`rigid_insertion_loss`.

    Returns
    -------
    FoundationResponse
        Its ``dof_labels`` are the bolted body's only.
    """
    excitation = _excitation(input)
    load = _check_load(system, excitation)
    name = _loaded_body(system, excitation, body)
    _, _, positions = _attachments(system, foundation)
    n = system.body_index[name]
    machine = system.bodies[n]
    freq = frequency_grid(frequencies_hz)
    omega = 2 * np.pi * freq
    recept = foundation.receptance_at(freq)
    k, nc = foundation.dofs, foundation.size
    transfer = np.vstack([point_transfer(p - machine.cog)[:k] for p in positions])
    # Rigid directions (zero rows and columns of R_f) constrain the machine,
    # u_r = T_r q = 0: solve in the null space N of T_r, q = N y.
    scale = np.abs(recept).max()
    rigid = np.abs(recept).max(axis=(0, 2)) + np.abs(recept).max(axis=(0, 1)) <= 1e-12 * scale
    t_r, t_f = transfer[rigid], transfer[~rigid]
    null = scipy.linalg.null_space(t_r) if rigid.any() else np.eye(6)
    flex = np.flatnonzero(~rigid)
    r_ff = recept[:, flex[:, None], flex[None, :]]
    mass = -omega[:, None, None] ** 2 * machine.mass_matrix
    m, nf = null.shape[1], len(flex)
    system_matrix = np.zeros((len(freq), m + nf, m + nf), dtype=complex)
    system_matrix[:, :m, :m] = null.T @ mass @ null
    system_matrix[:, :m, m:] = null.T @ t_f.T
    system_matrix[:, m:, :m] = t_f @ null
    system_matrix[:, m:, m:] = -r_ff
    applied = load[6 * n:6 * n + 6]
    rhs = np.concatenate([null.T @ applied, np.zeros(nf)])
    try:
        x = np.linalg.solve(system_matrix, np.broadcast_to(rhs[:, None],
                                                           (len(freq), m + nf, 1)))[..., 0]
    except np.linalg.LinAlgError:
        raise AnalysisError("the bolted machine's equations are singular: its motion meets "
                            "no stiffness of the foundation in some direction") from None
    q = x[:, :m] @ null.T
    f = np.zeros((len(freq), nc), dtype=complex)
    f[:, flex] = x[:, m:]
    # the forces in rigid directions are statically indeterminate: take the
    # smallest set that balances the machine (minimum norm)
    residual = applied[None] - np.einsum("ab,fb->fa", machine.mass_matrix, q) \
        * -omega[:, None] ** 2 - f[:, flex] @ t_f
    if rigid.any():
        f[:, rigid] = residual @ np.linalg.pinv(t_r.T).T
    u = np.einsum("fab,fb->fa", recept, f)
    shape = (len(freq), len(foundation.points), k)
    return FoundationResponse(
        frequencies_hz=freq, points=foundation.points, positions=positions,
        point_dofs=POINT_DOFS[k], forces=f.reshape(shape),
        displacements_at_points=u.reshape(shape),
        dof_labels=system.dof_labels[6 * n:6 * n + 6], displacements=q,
        input_power=_power(load[6 * n:6 * n + 6], q, omega), excitation=excitation)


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


def insertion_loss(system: System, foundation: Foundation, frequencies_hz: ArrayLike,
                   input: str | Mapping[str, complex], measure: str = "power",
                   body: str | None = None) -> InsertionLoss:
    """Insertion loss of the mounting on a flexible foundation, dB.

    The reference is :func:`bolted_response`: the machine bolted directly to
    the same foundation at the same points.

    Parameters
    ----------
    system, foundation, frequencies_hz, input
        As for :func:`foundation_response`.
    measure : {"power", "velocity", "force"}
        ``"power"``: ``10 log10(P_bolted / P_isolated)`` of the total power
        into the foundation; ``"velocity"`` and ``"force"``: ``10 log10`` of
        the ratio of the sums over points and DOFs of ``|v|^2`` or ``|F|^2``.
    body : str, optional
        The body bolted down (default: the one the loads act on).
    """
    if measure not in _MEASURES:
        raise AnalysisError(f'unknown measure "{measure}"{did_you_mean(measure, _MEASURES)}; '
                            f"use one of {', '.join(_MEASURES)}")
    isolated = _measure(foundation_response(system, foundation, frequencies_hz, input), measure)
    reference = _measure(bolted_response(system, foundation, frequencies_hz, input, body),
                         measure)
    return InsertionLoss(frequencies_hz=frequency_grid(frequencies_hz),
                         values_db=10 * np.log10(reference / isolated), measure=measure,
                         reference=reference, isolated=isolated)


def rigid_insertion_loss(system: System, frequencies_hz: ArrayLike,
                         input: str | Mapping[str, complex], measure: str = "force",
                         about: ArrayLike = (0.0, 0.0, 0.0)) -> InsertionLoss:
    """Insertion loss of the mounting on a rigid foundation, in terms of force, dB.

    On a rigid foundation nothing moves and no power flows into it.  A
    machine bolted to it does not move either, so the foundation takes the
    applied load's resultant whatever the frequency; with the isolators it
    takes the resultant of the transmitted forces.  The insertion loss is
    ``20 log10(|R_rigid| / |R_isolated|)`` of that resultant.

    Parameters
    ----------
    system, frequencies_hz, input
        As for :func:`vibiso.analysis.response.transmitted_forces`.
    measure : {"force", "moment"} or a component ``"Fx"`` ... ``"Mz"``
        ``"force"``: the magnitude of the resultant force vector;
        ``"moment"``: of the resultant moment about ``about``.
    about : (3,) array_like
        The reference point of the moments.
    """
    choices = ("force", "moment", *LOAD_NAMES)
    if measure not in choices:
        raise AnalysisError(f'unknown measure "{measure}"{did_you_mean(measure, choices)}; '
                            f"use one of {', '.join(choices)}")
    excitation = _excitation(input)
    if measure in ("force", "moment"):
        rows = slice(0, 3) if measure == "force" else slice(3, 6)
    else:
        rows = slice(LOAD_NAMES.index(measure), LOAD_NAMES.index(measure) + 1)
    rigid = load_resultant(system, _check_load(system, excitation), about)[rows]
    reference_value = float((np.abs(rigid) ** 2).sum())
    if reference_value == 0:
        raise AnalysisError(f'the load has no resultant {measure}: a machine bolted down passes '
                            f"none, and the insertion loss of that {measure} is undefined")
    isolated = transmitted_forces(system, frequencies_hz, excitation).resultant(about)[:, rows]
    isolated_value = (np.abs(isolated) ** 2).sum(axis=1)
    reference = np.full(isolated_value.shape, reference_value)
    with np.errstate(divide="ignore"):
        values = 10 * np.log10(reference / isolated_value)
    return InsertionLoss(frequencies_hz=frequency_grid(frequencies_hz), values_db=values,
                         measure=measure, reference=reference, isolated=isolated_value)
