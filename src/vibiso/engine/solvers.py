"""Exact frequency-response solvers, the fastest one chosen automatically.

Every path solves ``Z(w) q = F`` for the loads asked for and returns only the
outputs asked for, ``O q`` with an output map ``O`` (rows of DOFs, or the
local deflections of chosen isolators), in frequency chunks so that memory
does not grow with the number of frequencies beyond the outputs themselves.

``"modal"``
    Real modes, when no isolator has a frequency table and the damping is
    proportional (``Phi^T D Phi`` and ``Phi^T C Phi`` diagonal, e.g. one loss
    factor on every spring): ``H = Phi diag(1/(l_k + i d_k + i w c_k - w^2)) Phi^T``.
``"complex-modal"``
    Complex modes of ``(K + iD, M)``, when there is no viscous damping and no
    table but the structural damping is not proportional.  Used only when
    the modes come out M-orthonormal (they may not for repeated eigenvalues);
    0 Hz, which has no hysteresis, is solved directly.
``"condensed"``
    Exact block elimination of the intermediate masses of two-stage
    isolators, which touch only their two neighbours: a 6x6 solve per mass
    and frequency, then a dense solve of the remaining bodies.  Chosen when
    intermediate masses are most of the DOFs; exact with frequency tables.
``"direct"``
    The dynamic stiffness of all DOFs, batched over frequency.
``"sparse"``
    A sparse LU (``scipy.sparse.linalg.splu``) of the assembled sparse
    ``Z(w)`` at each frequency: chosen when its estimated cost (from the fill of
    the sparse factors, :attr:`vibiso.engine.plan.Plan.sparse_fill`) is below the
    dense paths' (a dense solve per frequency, or a dense eigen-solution).

``"auto"`` takes the cheapest of the accurate paths by the plan's estimate
(:func:`choose_method`, :meth:`vibiso.engine.plan.Plan.costs`).

Every path agrees with ``"direct"`` to rounding (tests/engine/test_solvers.py,
tests/engine/test_dispatch.py), with one limit: the modal paths add up modes whose
terms ``1 / (l_k - w^2)`` all tend to ``-1 / w^2``, so far above the highest
natural frequency their relative error grows like ``eps (f / f_1)^2``
(``f_1`` the lowest non-zero natural frequency): about 1e-5 at 1 MHz on the
paper's two-stage example (``f_1`` = 3.46 Hz; 1.5e-9 at 10 kHz).  ``"auto"``
therefore leaves the modal paths for a grid whose predicted error
``eps (f_max / f_1)^2`` exceeds :data:`MODAL_ACCURACY` (above 2.3 kHz there).

An undamped model (no loss factor, viscous damping or frequency table)
driven exactly at a natural frequency (``w^2`` equal to the computed
eigenvalue to the last bit, as when a printed natural frequency is passed
back) has no finite response: every path raises
:class:`~vibiso.errors.AnalysisError` naming the mode, instead of the modal
path's NaN and the direct solve's rounding-sized number.  (Checked from the
real modes for models of at most :data:`SPARSE_LIMIT` DOFs; the sparse LU
refuses an exactly singular ``Z``.)  Within :data:`NEAR_RESONANCE` of one
the response is finite and huge, and the modal paths know it only as well
as the eigenvalue; there ``"auto"`` solves directly, from the matrices'
own entries.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, TypeGuard

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg
from numpy.typing import ArrayLike, NDArray

from ..errors import AnalysisError
from ..model.units import angular, hertz
from .condensed import (
    CHUNK_ENTRIES,
    condensable,
    loads_at,
    observe_outputs,
    outer_positions,
    solve_condensed,
)
from .elements import complex_stiffness, warn_outside_tables
from .plan import SPLU_OPTIONS, Plan, plan_for

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["METHODS", "CHUNK_ENTRIES", "SPARSE_LIMIT", "choose_method", "solve",
           "check_static", "check_resonance"]

METHODS = ("auto", "direct", "modal", "complex-modal", "condensed", "sparse")
#: Above this many DOFs, ``"auto"`` uses the sparse LU unless the model condenses.
SPARSE_LIMIT = 1500
#: ``"auto"`` leaves the modal paths for grids whose predicted relative error
#: ``eps (f_max / f_1)^2`` is above this (see the module docstring).
MODAL_ACCURACY = 1e-10
#: ``|l_k - w^2| <= RESONANCE_TOLERANCE l_k`` is a resonance of an undamped model.  Zero:
#: only an exact hit is refused (or the natural frequency exactly as
#: :class:`~vibiso.engine.modes.Modes` reports it, which may differ from ``sqrt(l_k)`` by
#: the rounding of the Hz to rad/s round trip), since one bit away the response is finite.
RESONANCE_TOLERANCE = 0.0
#: An undamped model driven within this relative distance of ``l_k`` by ``w^2`` is
#: not given to the modal paths by ``"auto"``.
NEAR_RESONANCE = 1e-12


def choose_method(system: System, frequencies_hz: NDArray[np.float64] | None = None, *,
                  nout: int = 1, nin: int = 1, plan: Plan | None = None) -> str:
    """The path :func:`solve` takes for ``system`` with ``method="auto"``.

    The cheapest path by the plan's estimate (:meth:`Plan.costs`, from the number of
    DOFs, the sparse factors' fill, the numbers of frequencies, outputs ``nout`` and
    loads ``nin``, and whether the eigenpairs are in hand; without ``frequencies_hz``
    a grid of :data:`~vibiso.engine.plan.DEFAULT_NFREQ`), among those that are
    accurate: the modal paths need no frequency table and proportional damping (or,
    for the complex modes, structural damping only and an M-orthonormal basis), and
    with ``frequencies_hz``, a grid on which they would lose digits
    (:data:`MODAL_ACCURACY`) or an undamped model near resonance
    (:data:`NEAR_RESONANCE`) is not given to them.  The choice and its reason are
    appended to ``plan.decisions``.
    """
    plan = plan_for(system, plan)
    nfreq = None if frequencies_hz is None else len(frequencies_hz)
    costs = plan.costs(nfreq, nout, nin)
    skipped = []
    for path in sorted(costs, key=costs.__getitem__):
        if path in ("modal", "complex-modal"):
            if _beyond_modal_limit(plan, frequencies_hz):
                skipped.append(f"{path}: would lose digits at the highest frequency")
                continue
            if _resonant(plan, frequencies_hz, NEAR_RESONANCE):
                skipped.append(f"{path}: near an undamped resonance")
                continue
            basis = plan.modal_basis if path == "modal" else plan.complex_basis
            if basis is None:
                skipped.append(f"{path}: no such basis for this damping")
                continue
        estimate = ", ".join(f"{p} {costs[p]:.2g}" for p in sorted(costs, key=costs.__getitem__))
        reason = f"auto chose {path!r} by estimated cost ({estimate} flop-equivalents)"
        if skipped:
            reason += "; skipped " + "; ".join(skipped)
        plan.decisions.append(reason)
        return path
    raise AssertionError("the direct path is always eligible")  # pragma: no cover


def _beyond_modal_limit(plan: Plan, frequencies_hz) -> bool:
    if frequencies_hz is None or not len(frequencies_hz):
        return False
    pairs = plan.eigenpairs()
    elastic = pairs.eigenvalues[pairs.nrigid:]
    if not elastic.size:
        return False
    if elastic[0] <= 0:  # a numerically zero elastic mode: the modal sum cannot be trusted
        return True
    predicted = np.finfo(float).eps * angular(np.max(frequencies_hz)) ** 2 / elastic[0]
    return bool(predicted > MODAL_ACCURACY)


def check_static(system: System, freq: NDArray[np.float64], *,
                 plan: Plan | None = None) -> None:
    """Refuse 0 Hz for a model with rigid-body modes (its stiffness is singular)."""
    if not np.any(np.asarray(freq) == 0):
        return
    if len(plan_for(system, plan).rigid):
        raise AnalysisError(
            "the response at 0 Hz is undefined: the model has rigid-body modes "
            "(some motion meets no spring), so its stiffness matrix is singular")


def _undamped(system: System) -> bool:
    return not any(iso.loss_factor or iso.table is not None or np.any(iso.damping)
                   for iso in system.isolators)


def _resonant(plan: Plan, freq, tolerance: float):
    """``(frequency index, mode index)`` of an undamped model driven within ``tolerance``
    of a natural frequency, or None (also for models too large for dense modes)."""
    system = plan.system
    if freq is None or system.ndof > SPARSE_LIMIT or not _undamped(system):
        return None
    freq = np.asarray(freq, dtype=float)
    pairs = plan.eigenpairs()
    eigenvalues = pairs.eigenvalues
    elastic = np.arange(pairs.nrigid, len(eigenvalues))
    w2 = angular(freq) ** 2
    lam = eigenvalues[elastic]
    hit = (np.abs(lam[None, :] - w2[:, None]) <= tolerance * lam[None, :]) & (w2[:, None] > 0)
    hit |= freq[:, None] == hertz(np.sqrt(lam))[None, :]  # a natural frequency passed back
    if not hit.any():
        return None
    f, k = np.argwhere(hit)[0]
    return int(f), int(elastic[k])


def check_resonance(system: System, freq: NDArray[np.float64], *,
                    plan: Plan | None = None) -> None:
    """Refuse to drive an undamped model exactly at a natural frequency (infinite response)."""
    plan = plan_for(system, plan)
    hit = _resonant(plan, freq, RESONANCE_TOLERANCE)
    if hit is not None:
        f, mode = hit
        natural = hertz(np.sqrt(plan.eigenpairs().eigenvalues[mode]))
        raise AnalysisError(
            f"the model is undamped and {freq[f]:.17g} Hz is the natural frequency of mode "
            f"{mode + 1} ({natural:.17g} Hz): the response there is infinite; add damping "
            "(a loss factor) or leave out that frequency")


def _is_sparse(a: object) -> TypeGuard[scipy.sparse.sparray | scipy.sparse.spmatrix]:
    """``scipy.sparse.issparse``, told to the checker (scipy has no types)."""
    return scipy.sparse.issparse(a)


def solve(system: System, frequencies_hz: NDArray[np.float64], loads: ArrayLike,
          observe: ArrayLike | scipy.sparse.sparray | scipy.sparse.spmatrix,
          method: str = "auto",
          added: tuple[NDArray[np.intp], NDArray[np.complex128]] | None = None, *,
          plan: Plan | None = None) -> tuple[NDArray, str]:
    """Outputs ``observe @ q`` of the response ``q`` to each load column.

    Parameters
    ----------
    system : System
    frequencies_hz : (nfreq,) ndarray
        A grid the analysis checked (:func:`vibiso.analysis.response.frequency_grid`),
        not checked again here.
    loads : (ndof, nloads) or (nfreq, ndof, nloads) array_like
        Generalised loads at the CoGs: the same at every frequency, or one
        load matrix per frequency (base motion, unbalance ``w^2``, ...).
    observe : (nout, ndof) array_like or sparse matrix
        The output map.
    method : {"auto", "direct", "modal", "complex-modal", "condensed", "sparse"}
    added : (dofs, matrices), optional
        A dynamic stiffness added to ``Z(w)``: ``(k,)`` global DOFs of ordinary
        bodies and ``(nfreq, k, k)`` complex matrices (a flexible foundation seen
        through the grounded isolators).  Served by the condensed path only
        (:func:`vibiso.engine.condensed.outer_positions`).
    plan : Plan, optional
        The solver plan of ``system`` (:func:`vibiso.engine.plan.plan_for`), which holds
        its matrices, eigenpairs and factorisations for the next call.

    Returns
    -------
    values : (nfreq, nout, nloads) complex ndarray
    method : str
        The path taken (the path's name alone; with ``"auto"`` the reason for the
        choice is in ``plan.decisions``).
    """
    plan = plan_for(system, plan)
    freq = np.asarray(frequencies_hz, dtype=float)  # checked by the analysis: frequency_grid
    loads = np.asarray(loads, dtype=complex)
    if loads.ndim not in (2, 3) or loads.shape[-2] != system.ndof \
            or (loads.ndim == 3 and loads.shape[0] != len(freq)):
        raise AnalysisError(f"loads must be (ndof, nloads) = ({system.ndof}, n) or (nfreq, "
                            f"ndof, nloads) = ({len(freq)}, {system.ndof}, n), got shape "
                            f"{loads.shape}")
    if not np.all(np.isfinite(loads)):
        raise AnalysisError("the loads must be finite (a load amplitude is NaN or infinite)")
    if not _is_sparse(observe):
        observe = np.asarray(observe, dtype=float)
    elif system.ndof <= SPARSE_LIMIT:  # small: a dense real product is faster
        observe = observe.toarray()
    if method not in METHODS:
        raise AnalysisError(f"unknown method {method!r}; use one of {', '.join(METHODS)}")
    check_static(system, freq, plan=plan)
    check_resonance(system, freq, plan=plan)
    warn_outside_tables(system.isolators, freq)
    chosen = method if method != "auto" else choose_method(
        system, freq, nout=observe.shape[0], nin=loads.shape[-1], plan=plan)
    tabled = any(iso.table is not None for iso in system.isolators)
    if added is not None:
        positions = outer_positions(system, added[0], plan=plan) \
            if chosen == "condensed" else None
        if positions is None:
            raise AnalysisError("a stiffness added at the interface needs the condensed path "
                                "with the DOFs on ordinary bodies")
        added = (positions, np.asarray(added[1], dtype=complex))
    try:
        if added is not None:
            return solve_condensed(system, freq, loads, observe, added, plan=plan), chosen
        return _dispatch(plan, freq, loads, observe, chosen, tabled)
    except np.linalg.LinAlgError:
        raise _singular_error(plan, freq, chosen) from None


def _singular_error(plan: Plan, freq: NDArray[np.float64], chosen: str) -> AnalysisError:
    """The AnalysisError for a solve that LAPACK found exactly singular, naming the first
    frequency at which the dynamic stiffness is (numerically) singular."""
    where = None
    system = plan.system
    if system.ndof <= SPARSE_LIMIT:
        mats = plan.matrices
        chunk = max(1, CHUNK_ENTRIES // system.ndof**2)
        for start in range(0, len(freq), chunk):
            part = freq[start:start + chunk]
            z = mats.dynamic_stiffness(angular(part))
            try:
                np.linalg.solve(z, np.ones(z.shape[:2] + (1,)))
            except np.linalg.LinAlgError:
                for f, one in zip(part, z):
                    try:
                        np.linalg.solve(one, np.ones(len(one)))
                    except np.linalg.LinAlgError:
                        where = f"at {f:.17g} Hz"
                        break
                break
    if where is None:  # singular in an intermediate step (an intermediate mass's block)
        where = f"at a frequency between {freq.min():.17g} and {freq.max():.17g} Hz"
    return AnalysisError(
        f"the dynamic stiffness is numerically singular {where} (the "
        f"{chosen!r} solve failed): its entries span too many orders of magnitude for double "
        "precision (a stiffness, or a lever arm between an isolator's point and its body's "
        "CoG, far out of scale with the rest), or an undamped resonance; check the model's "
        "values")


def _dispatch(plan, freq, loads, observe, chosen, tabled):
    system = plan.system
    if chosen == "modal":
        basis = None if tabled else plan.modal_basis
        if basis is None:
            raise AnalysisError("the modal path needs proportional damping and no "
                                "frequency table; use method='auto'")
        return _modal(basis, freq, loads, observe), chosen
    if chosen == "complex-modal":
        basis = None if tabled or np.any(plan.matrices.damping) else plan.complex_basis
        if basis is None:
            raise AnalysisError("the complex-modal path needs structural damping only, no "
                                "frequency table and well-separated complex modes; use "
                                "method='auto'")
        values = _complex_modal(basis, freq, loads, observe)
        static = freq == 0
        if static.any():
            values[static] = _direct(plan, freq[static],
                                     loads[static] if loads.ndim == 3 else loads, observe)
        return values, chosen
    if chosen == "condensed" and not condensable(system):
        raise AnalysisError("the condensed path needs every intermediate mass to join only "
                            "ordinary bodies or the ground; use method='auto'")
    if chosen == "condensed":
        return solve_condensed(system, freq, loads, observe, plan=plan), chosen
    if chosen == "sparse":
        return _sparse(plan, freq, loads, observe), chosen
    return _direct(plan, freq, loads, observe), chosen


def _modal(basis, freq, loads, observe):
    eigenvalues, shapes, structural, damping = basis
    w = angular(freq)
    observed = np.asarray(observe @ shapes)
    modal_loads = shapes.T @ loads
    # frequencies x modes: the modal complex stiffness l_k + i sign(w) d_k + i w c_k (the
    # element layer's one formula, on the diagonal modal matrices) minus w^2
    h = complex_stiffness(eigenvalues, structural, damping, w)[:, 0]
    h.real -= w[:, None] ** 2
    if modal_loads.ndim == 2 and modal_loads.shape[1] == 1 and np.isrealobj(observed):
        # One load: the weights in place, then one real product on their float view with
        # the output map interleaved for real and imaginary parts, frequency first (so a
        # frequency's numbers do not depend on how many others share the product).
        np.divide(modal_loads[:, 0], h, out=h)
        return (h.view(float) @ _interleaved(observed)).view(complex)[:, :, None]
    return _superpose(observed, 1.0 / h, modal_loads)


def _interleaved(observed: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(2 nmodes, 2 nout)``: ``observed.T`` on the even and on the odd rows and columns."""
    out = np.zeros((2 * observed.shape[1], 2 * observed.shape[0]))
    out[0::2, 0::2] = observed.T
    out[1::2, 1::2] = observed.T
    return out


def _superpose(observed, modal_receptance, modal_loads):
    """``(nfreq, nout, nloads)``: ``observed @ diag(h(f)) @ modal_loads`` at each frequency.

    ``modal_loads`` is ``(nmodes, nloads)``, or ``(nfreq, nmodes, nloads)`` for
    loads that change with frequency.
    """
    nloads = modal_loads.shape[-1]
    if nloads == 1:  # one load: one product over all frequencies, real BLAS on each part
        weighted = modal_receptance * modal_loads[..., 0]
        if np.isrealobj(observed):
            product = weighted.real @ observed.T + 1j * (weighted.imag @ observed.T)
        else:
            product = weighted @ observed.T
        return product[:, :, None]
    per_freq = modal_loads if modal_loads.ndim == 3 else modal_loads[None]
    return observed @ (modal_receptance[:, :, None] * per_freq)


def _complex_modal(basis, freq, loads, observe):
    eigenvalues, shapes = basis
    w2 = (angular(freq)[:, None]) ** 2
    return _superpose(np.asarray(observe @ shapes), 1.0 / (eigenvalues - w2),
                      shapes.T @ loads)


def _direct(plan, freq, loads, observe):
    system, mats = plan.system, plan.matrices
    omega = angular(freq)
    out = np.empty((len(freq), observe.shape[0], loads.shape[-1]), dtype=complex)
    chunk = max(1, CHUNK_ENTRIES // system.ndof**2)
    for start in range(0, len(freq), chunk):
        part = slice(start, start + chunk)
        z = mats.dynamic_stiffness(omega[part])
        q = np.linalg.solve(z, loads_at(loads, part, len(z)))
        out[part] = observe_outputs(observe, q)
    return out


def _sparse(plan, freq, loads, observe):
    """One sparse LU of ``Z(w)`` per frequency."""
    mats = plan.sparse
    omega = angular(freq)
    out = np.empty((len(freq), observe.shape[0], loads.shape[-1]), dtype=complex)
    for f, w in enumerate(omega):
        try:
            lu = scipy.sparse.linalg.splu(mats.dynamic_stiffness(w), **SPLU_OPTIONS)
        except RuntimeError:
            raise AnalysisError(f"the dynamic stiffness is numerically singular at "
                                f"{freq[f]:.17g} Hz: an undamped resonance, motion that meets "
                                "no spring, or entries that span too many orders of magnitude "
                                "for double precision") from None
        q = lu.solve(np.ascontiguousarray(loads[f] if loads.ndim == 3 else loads))
        out[f] = np.asarray(observe @ q)
    return out
