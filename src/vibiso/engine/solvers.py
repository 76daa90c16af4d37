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
    ``Z(w)`` at each frequency: chosen for models of more than
    :data:`SPARSE_LIMIT` DOFs that the condensed path does not serve, where a
    dense matrix (and a dense eigen-decomposition) would not fit in time.

Every path agrees with ``"direct"`` to rounding (tests/test_solvers.py,
tests/test_dispatch.py), with one limit: the modal paths add up modes whose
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

from collections import defaultdict
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg
from numpy.typing import NDArray

from ..errors import AnalysisError
from ..model.units import angular, hertz
from .assembly import sparse_matrices
from .modes import is_rigid
from .elements import (MountTypes, element_dynamic_stiffness, element_map, mount_types,
                       type_stiffness, warn_outside_tables)

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["METHODS", "choose_method", "solve", "check_static", "check_resonance"]

METHODS = ("auto", "direct", "modal", "complex-modal", "condensed", "sparse")
#: Above this many DOFs, ``"auto"`` uses the sparse LU unless the model condenses.
SPARSE_LIMIT = 1500
#: ``"auto"`` leaves the modal paths for grids whose predicted relative error
#: ``eps (f_max / f_1)^2`` is above this (see the module docstring).
MODAL_ACCURACY = 1e-10
#: ``|l_k - w^2| <= RESONANCE_TOLERANCE l_k`` is a resonance of an undamped model.  Zero:
#: only an exact hit is refused, since one bit away the response is finite (and tested).
RESONANCE_TOLERANCE = 0.0
#: An undamped model driven within this relative distance of ``l_k`` by ``w^2`` is
#: not given to the modal paths by ``"auto"``.
NEAR_RESONANCE = 1e-12
#: Relative size of off-diagonal modal damping below which damping is proportional.
PROPORTIONAL_TOLERANCE = 1e-10
#: Largest deviation of the complex modes from M-orthonormality that is accepted; a
#: worse basis (nearly repeated eigenvalues) loses digits, so the path is not used.
COMPLEX_BASIS_TOLERANCE = 1e-12
#: Complex entries per chunk of batched matrices.
CHUNK_ENTRIES = 4_000_000


def _modal_basis(system: System):
    """Real modes and the modal damping, if the damping is proportional."""
    mats = system.matrices
    eigenvalues, shapes = scipy.linalg.eigh(mats.stiffness, mats.mass)
    out = {}
    for name, matrix in (("structural", mats.structural), ("damping", mats.damping)):
        modal = shapes.T @ matrix @ shapes
        diagonal = np.diag(modal).copy()
        off = modal - np.diag(diagonal)
        scale = max(np.abs(diagonal).max(), np.abs(mats.stiffness).max() * 1e-300, 1e-300)
        if np.abs(off).max() > PROPORTIONAL_TOLERANCE * scale:
            return None
        out[name] = diagonal
    return eigenvalues, shapes, out["structural"], out["damping"]


def choose_method(system: System, frequencies_hz: NDArray[np.float64] | None = None) -> str:
    """The path :func:`solve` takes for ``system`` with ``method="auto"``.

    With ``frequencies_hz``, a grid on which the modal paths would lose
    digits (:data:`MODAL_ACCURACY`) or an undamped model near resonance
    (:data:`NEAR_RESONANCE`) is not given to the modal paths.
    """
    tabled = any(iso.table is not None for iso in system.isolators)
    intermediate = sum(1 for b in system.bodies if b.intermediate_of is not None)
    condenses = 6 * intermediate >= system.ndof / 2 and _condensable(system)
    if system.ndof > SPARSE_LIMIT:
        return "condensed" if condenses else "sparse"
    if not tabled and not _beyond_modal_limit(system, frequencies_hz) \
            and not _resonant(system, frequencies_hz, NEAR_RESONANCE):
        if _cached(system, "modal") is not None:
            return "modal"
        if not np.any(system.matrices.damping) and _cached(system, "complex") is not None:
            return "complex-modal"
    if condenses:
        return "condensed"
    return "direct"


def _beyond_modal_limit(system: System, frequencies_hz) -> bool:
    if frequencies_hz is None or not len(frequencies_hz):
        return False
    eigenvalues = _eigenvalues(system)
    elastic = eigenvalues[~is_rigid(eigenvalues)]
    if not elastic.size:
        return False
    predicted = np.finfo(float).eps * angular(np.max(frequencies_hz)) ** 2 / elastic[0]
    return bool(predicted > MODAL_ACCURACY)


def _eigenvalues(system: System) -> NDArray[np.float64]:
    """The generalised eigenvalues of (K, M), ascending (computed once per system)."""
    cache = system.__dict__.setdefault("_solver_cache", {})
    if "eigenvalues" not in cache:
        basis = _cached(system, "modal")
        cache["eigenvalues"] = basis[0] if basis is not None else scipy.linalg.eigh(
            system.matrices.stiffness, system.matrices.mass, eigvals_only=True)
    return cache["eigenvalues"]


def check_static(system: System, freq: NDArray[np.float64]) -> None:
    """Refuse 0 Hz for a model with rigid-body modes (its stiffness is singular)."""
    if not np.any(np.asarray(freq) == 0):
        return
    if is_rigid(_eigenvalues(system)).any():
        raise AnalysisError(
            "the response at 0 Hz is undefined: the model has rigid-body modes "
            "(some motion meets no spring), so its stiffness matrix is singular")


def _undamped(system: System) -> bool:
    return not any(iso.loss_factor or iso.table is not None or np.any(iso.damping)
                   for iso in system.isolators)


def _resonant(system: System, freq, tolerance: float):
    """``(frequency index, mode index)`` of an undamped model driven within ``tolerance``
    of a natural frequency, or None (also for models too large for dense modes)."""
    if freq is None or system.ndof > SPARSE_LIMIT or not _undamped(system):
        return None
    freq = np.asarray(freq, dtype=float)
    eigenvalues = _eigenvalues(system)
    elastic = np.flatnonzero(~is_rigid(eigenvalues))
    w2 = angular(freq) ** 2
    lam = eigenvalues[elastic]
    hit = (np.abs(lam[None, :] - w2[:, None]) <= tolerance * lam[None, :]) & (w2[:, None] > 0)
    if not hit.any():
        return None
    f, k = np.argwhere(hit)[0]
    return int(f), int(elastic[k])


def check_resonance(system: System, freq: NDArray[np.float64]) -> None:
    """Refuse to drive an undamped model exactly at a natural frequency (infinite response)."""
    hit = _resonant(system, freq, RESONANCE_TOLERANCE)
    if hit is not None:
        f, mode = hit
        natural = hertz(np.sqrt(_eigenvalues(system)[mode]))
        raise AnalysisError(
            f"the model is undamped and {freq[f]:.17g} Hz is the natural frequency of mode "
            f"{mode + 1} ({natural:.17g} Hz): the response there is infinite; add damping "
            "(a loss factor) or leave out that frequency")


def _cached(system: System, kind: str):
    """Modal bases are computed once per system (it is immutable)."""
    cache = system.__dict__.setdefault("_solver_cache", {})
    if kind not in cache:
        cache[kind] = _modal_basis(system) if kind == "modal" else _complex_basis(system)
    return cache[kind]


def _complex_basis(system: System):
    mats = system.matrices
    eigenvalues, shapes = scipy.linalg.eig(mats.stiffness + 1j * mats.structural, mats.mass)
    norms = np.sqrt(np.einsum("ik,ij,jk->k", shapes, mats.mass, shapes))
    if np.any(norms == 0):
        return None
    shapes = shapes / norms
    gram = shapes.T @ mats.mass @ shapes
    if np.abs(gram - np.eye(len(gram))).max() > COMPLEX_BASIS_TOLERANCE:
        return None  # (nearly) repeated eigenvalues: the basis is ill-conditioned
    return eigenvalues, shapes


def solve(system: System, frequencies_hz: NDArray[np.float64], loads: NDArray[np.complex128],
          observe: NDArray[np.float64], method: str = "auto") -> tuple[NDArray, str]:
    """Outputs ``observe @ q`` of the response ``q`` to each load column.

    Parameters
    ----------
    system : System
    frequencies_hz : (nfreq,) ndarray
    loads : (ndof, nloads) or (nfreq, ndof, nloads) array_like
        Generalised loads at the CoGs: the same at every frequency, or one
        load matrix per frequency (base motion, unbalance ``w^2``, ...).
    observe : (nout, ndof) array_like or sparse matrix
        The output map.
    method : {"auto", "direct", "modal", "complex-modal", "condensed", "sparse"}

    Returns
    -------
    values : (nfreq, nout, nloads) complex ndarray
    method : str
        The path taken.
    """
    freq = np.asarray(frequencies_hz, dtype=float)
    if freq.ndim != 1 or not np.all(np.isfinite(freq)) or np.any(freq < 0):
        raise AnalysisError("frequencies_hz must be a 1-D array of finite frequencies >= 0")
    loads = np.asarray(loads, dtype=complex)
    if loads.ndim not in (2, 3) or loads.shape[-2] != system.ndof \
            or (loads.ndim == 3 and loads.shape[0] != len(freq)):
        raise AnalysisError(f"loads must be (ndof, nloads) = ({system.ndof}, n) or (nfreq, "
                            f"ndof, nloads) = ({len(freq)}, {system.ndof}, n), got shape "
                            f"{loads.shape}")
    if not np.all(np.isfinite(loads)):
        raise AnalysisError("the loads must be finite (a load amplitude is NaN or infinite)")
    if not scipy.sparse.issparse(observe):
        observe = np.asarray(observe, dtype=float)
    if method not in METHODS:
        raise AnalysisError(f"unknown method {method!r}; use one of {', '.join(METHODS)}")
    check_static(system, freq)
    check_resonance(system, freq)
    warn_outside_tables(system.isolators, freq)
    chosen = choose_method(system, freq) if method == "auto" else method
    tabled = any(iso.table is not None for iso in system.isolators)
    if chosen == "modal":
        basis = None if tabled else _cached(system, "modal")
        if basis is None:
            raise AnalysisError("the modal path needs proportional damping and no "
                                "frequency table; use method='auto'")
        return _modal(basis, freq, loads, observe), chosen
    if chosen == "complex-modal":
        basis = None if tabled or np.any(system.matrices.damping) else _cached(system, "complex")
        if basis is None:
            raise AnalysisError("the complex-modal path needs structural damping only, no "
                                "frequency table and well-separated complex modes; use "
                                "method='auto'")
        values = _complex_modal(basis, freq, loads, observe)
        static = freq == 0
        if static.any():
            values[static] = _direct(system, freq[static],
                                     loads[static] if loads.ndim == 3 else loads, observe)
        return values, chosen
    if chosen == "condensed" and not _condensable(system):
        raise AnalysisError("the condensed path needs every intermediate mass to join only "
                            "ordinary bodies or the ground; use method='auto'")
    if chosen == "condensed":
        return _condensed(system, freq, loads, observe), chosen
    if chosen == "sparse":
        return _sparse(system, freq, loads, observe), chosen
    return _direct(system, freq, loads, observe), chosen


def _modal(basis, freq, loads, observe):
    eigenvalues, shapes, structural, damping = basis
    w = angular(freq)
    observed = np.asarray(observe @ shapes)
    modal_loads = shapes.T @ loads
    # frequencies x modes: l_k - w^2 + i sign(w) d_k + i w c_k (no hysteresis at 0 Hz)
    h = np.empty((len(freq), len(eigenvalues)), dtype=complex)
    h.real = eigenvalues - w[:, None] ** 2
    h.imag = np.sign(w)[:, None] * structural
    if np.any(damping):
        h.imag += w[:, None] * damping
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


def _observe(observe, q):
    """``(nfreq, nout, nloads)`` = ``observe @ q[f]`` for every frequency (sparse or dense)."""
    nf, ndof, nl = q.shape
    flat = observe @ q.transpose(1, 0, 2).reshape(ndof, nf * nl)
    return np.asarray(flat).reshape(-1, nf, nl).transpose(1, 0, 2)


def _loads_at(loads, part, nf):
    """``(nf, ndof, nloads)`` the loads of one frequency chunk (a view for constant loads)."""
    if loads.ndim == 3:
        return loads[part]
    return np.broadcast_to(loads, (nf, *loads.shape))


def _direct(system, freq, loads, observe):
    mats = system.matrices
    omega = angular(freq)
    out = np.empty((len(freq), observe.shape[0], loads.shape[-1]), dtype=complex)
    chunk = max(1, CHUNK_ENTRIES // system.ndof**2)
    for start in range(0, len(freq), chunk):
        part = slice(start, start + chunk)
        z = mats.dynamic_stiffness(omega[part])
        q = np.linalg.solve(z, _loads_at(loads, part, len(z)))
        out[part] = _observe(observe, q)
    return out


def _sparse(system, freq, loads, observe):
    """One sparse LU of ``Z(w)`` per frequency."""
    cache = system.__dict__.setdefault("_solver_cache", {})
    if "sparse" not in cache:
        cache["sparse"] = sparse_matrices(system)
    mats = cache["sparse"]
    omega = angular(freq)
    out = np.empty((len(freq), observe.shape[0], loads.shape[-1]), dtype=complex)
    for f, w in enumerate(omega):
        try:
            lu = scipy.sparse.linalg.splu(mats.dynamic_stiffness(w))
        except RuntimeError:
            raise AnalysisError(f"the dynamic stiffness is singular at {freq[f]:g} Hz: an "
                                "undamped resonance, or motion that meets no spring") from None
        q = lu.solve(np.ascontiguousarray(loads[f] if loads.ndim == 3 else loads))
        out[f] = np.asarray(observe @ q)
    return out


def _condensable(system: System) -> bool:
    """Every intermediate mass touches only ordinary bodies and the ground."""
    intermediate = {b.name for b in system.bodies if b.intermediate_of is not None}
    for iso in system.isolators:
        if iso.body_a in intermediate and iso.body_b in intermediate:
            return False
        if iso.body_a in intermediate and iso.body_b == iso.body_a:
            return False
    return True


def _element_blocks(system: System, omega: NDArray[np.float64]):
    """Per pair of bodies, the (nfreq, 6, 6) blocks of the dynamic stiffness."""
    blocks: dict[tuple[int, int], NDArray[np.complex128]] = defaultdict(
        lambda: np.zeros((len(omega), 6, 6), dtype=complex))
    for n, body in enumerate(system.bodies):
        blocks[n, n] -= omega[:, None, None] ** 2 * body.mass_matrix
    for iso in system.isolators:
        emap = element_map(system, iso)
        stiffness = element_dynamic_stiffness(iso, omega)
        block = np.einsum("ai,fab,bj->fij", emap.local, stiffness, emap.local)
        bodies = [d // 6 for d in emap.dofs[::6]]
        for r, body_r in enumerate(bodies):
            for c, body_c in enumerate(bodies):
                blocks[body_r, body_c] += block[:, 6 * r:6 * r + 6, 6 * c:6 * c + 6]
    return blocks


def _two_stage_plan(system: System):
    """Index arrays for eliminating all intermediate masses at once, or None.

    Applies when every intermediate mass has exactly two isolators: one from
    an ordinary body to it (``body_b`` is the mass) and one from it to an
    ordinary body or the ground (``body_a`` is the mass), as two-stage
    isolators are built.
    """
    cache = system.__dict__.setdefault("_solver_cache", {})
    if "plan" in cache:
        return cache["plan"]
    bodies, index = system.bodies, system.body_index
    inner = [n for n, b in enumerate(bodies) if b.intermediate_of is not None]
    outer = [n for n, b in enumerate(bodies) if b.intermediate_of is None]
    where = {n: k for k, n in enumerate(outer)}
    upper, lower, others = {}, {}, []
    for e, iso in enumerate(system.isolators):
        a, b = index[iso.body_a], index.get(iso.body_b)
        if b is not None and b not in where and a in where and b not in upper:
            upper[b] = e
        elif a not in where and (b is None or b in where) and a not in lower:
            lower[a] = e
        elif a in where and (b is None or b in where):
            others.append(e)
        else:
            cache["plan"] = None
            return None
    if not inner or set(upper) != set(inner) or set(lower) != set(inner):
        cache["plan"] = None
        return None
    isos = system.isolators
    maps = [element_map(system, iso) for iso in isos]
    g = {"au": [], "iu": [], "il": [], "bl": []}
    a_of, b_of = [], []
    for i in inner:
        up, low = maps[upper[i]].local, maps[lower[i]].local
        g["au"].append(up[:, :6])
        g["iu"].append(up[:, 6:])
        g["il"].append(low[:, :6])
        grounded = isos[lower[i]].body_b not in index
        g["bl"].append(np.zeros((6, 6)) if grounded else low[:, 6:])
        a_of.append(where[index[isos[upper[i]].body_a]])
        b_of.append(-1 if grounded else where[index[isos[lower[i]].body_b]])
    plan = {"inner": np.array(inner), "outer": outer, "where": where,
            "upper": [isos[upper[i]] for i in inner], "lower": [isos[lower[i]] for i in inner],
            "upper_types": mount_types([isos[upper[i]] for i in inner]),
            "lower_types": mount_types([isos[lower[i]] for i in inner]),
            "others": [(isos[e], maps[e]) for e in others],
            "a": np.array(a_of), "b": np.array(b_of),
            **{k: np.array(v) for k, v in g.items()},
            "mass": np.array([bodies[i].mass_matrix for i in inner])}
    cache["plan"] = plan
    return plan


def _stiffness_stack(types: MountTypes, omega):
    """``(n, nfreq, 6, 6)`` ``K*(w) + i w C`` of each isolator, evaluated once per mount type."""
    return type_stiffness(types.representatives, omega)[types.type_of]


def _mount_groups(system: System, plan) -> dict | None:
    """Identical two-stage mounts, for eliminating each kind once per frequency.

    Mounts are of one *type* when their springs (stiffness, damping, loss
    factor, table), intermediate mass and own-side maps are equal; a *group*
    is a type between the same two bodies.  For each group the sums
    ``sum_i A_i^T X B_i`` over its mounts are linear in ``X``: a real 36x36
    operator, built here once.
    """
    cache = system.__dict__.setdefault("_solver_cache", {})
    if "groups" in cache:
        return cache["groups"]
    types: dict[bytes, int] = {}
    type_of = []
    for n in range(len(plan["inner"])):
        up, low = plan["upper"][n], plan["lower"][n]
        key = b"".join([up.stiffness.tobytes(), low.stiffness.tobytes(), up.damping.tobytes(),
                        low.damping.tobytes(), np.array([up.loss_factor, low.loss_factor,
                                                         id(up.table), id(low.table)]).tobytes(),
                        plan["mass"][n].tobytes(), plan["iu"][n].tobytes(),
                        plan["il"][n].tobytes()])
        type_of.append(types.setdefault(key, len(types)))
    type_of = np.array(type_of)
    first = {t: int(np.flatnonzero(type_of == t)[0]) for t in range(len(types))}

    def operator(left, right, members):
        # vec(A^T X B) = T vec(X) with T[p, q, r, s] = sum_i A_i[r, p] B_i[s, q]
        return np.einsum("irp,isq->pqrs", left[members], right[members]).reshape(36, 36)

    groups = []
    for t in range(len(types)):
        for a_body in np.unique(plan["a"][type_of == t]):
            for b_body in np.unique(plan["b"][(type_of == t) & (plan["a"] == a_body)]):
                members = np.flatnonzero((type_of == t) & (plan["a"] == a_body)
                                         & (plan["b"] == b_body))
                au, bl = plan["au"], plan["bl"]
                groups.append({"type": t, "a": int(a_body), "b": int(b_body),
                               "aa": operator(au, au, members), "ab": operator(au, bl, members),
                               "ba": operator(bl, au, members), "bb": operator(bl, bl, members)})
    result = {"type_of": type_of, "first": first, "groups": groups, "count": len(types)}
    cache["groups"] = result
    return result


def _add_outer(system, plan, omega, schur) -> None:
    """Add the ordinary bodies' masses and the isolators joining only them to ``schur``.

    ``schur`` is ``(n_outer, n_outer, nfreq, 6, 6)``, by pairs of ordinary bodies.
    """
    for k, n in enumerate(plan["outer"]):
        schur[k, k] -= omega[:, None, None] ** 2 * system.bodies[n].mass_matrix
    for iso, emap in plan["others"]:
        block = emap.local.T @ element_dynamic_stiffness(iso, omega) @ emap.local
        ks = [plan["where"][d // 6] for d in emap.dofs[::6]]
        for r, kr in enumerate(ks):
            for c, kc in enumerate(ks):
                schur[kr, kc] += block[:, 6 * r:6 * r + 6, 6 * c:6 * c + 6]


def _condensed_by_type(system, plan, groups, freq, loads, observe):
    """Eliminate the intermediate masses once per mount type (no loads on them)."""
    inner, outer, a, b = plan["inner"], plan["outer"], plan["a"], plan["b"]
    n_outer, nl = len(outer), loads.shape[-1]
    t = lambda m: np.swapaxes(m, -1, -2)  # noqa: E731  (complex symmetric: transpose)
    out = np.empty((len(freq), observe.shape[0], nl), dtype=complex)
    omega_all = angular(freq)
    chunk = max(1, CHUNK_ENTRIES // (len(inner) * 6 * nl + (6 * n_outer) ** 2
                                     + 36 * 8 * groups["count"]))
    for start in range(0, len(freq), chunk):
        part = slice(start, start + chunk)
        omega = omega_all[part]
        nf = len(omega)
        per_type = []
        for ty in range(groups["count"]):
            n = groups["first"][ty]
            k_up, k_low = type_stiffness((plan["upper"][n], plan["lower"][n]), omega)
            g_iu, g_il = plan["iu"][n], plan["il"][n]
            u, low = k_up @ g_iu, k_low @ g_il
            z_ii = g_iu.T @ u + g_il.T @ low - omega[:, None, None] ** 2 * plan["mass"][n]
            w = np.linalg.inv(z_ii)
            w_ut, w_lt = w @ t(u), w @ t(low)
            per_type.append({"u": u, "l": low, "w_ut": w_ut, "w_lt": w_lt,
                             "aa": k_up - u @ w_ut, "ab": -(u @ w_lt), "ba": -(low @ w_ut),
                             "bb": k_low - low @ w_lt})
        schur = np.zeros((n_outer, n_outer, nf, 6, 6), dtype=complex)
        for g in groups["groups"]:
            x = per_type[g["type"]]
            pairs = [("aa", g["a"], g["a"])]
            if g["b"] >= 0:
                pairs += [("ab", g["a"], g["b"]), ("ba", g["b"], g["a"]), ("bb", g["b"], g["b"])]
            for name, r, c in pairs:
                schur[r, c] += (x[name].reshape(nf, 36) @ g[name].T).reshape(nf, 6, 6)
        _add_outer(system, plan, omega, schur)
        rhs = _loads_at(loads, part, nf).reshape(nf, -1, 6, nl)[:, outer] \
            .reshape(nf, 6 * n_outer, nl)
        dense = schur.transpose(2, 0, 3, 1, 4).reshape(nf, 6 * n_outer, 6 * n_outer)
        q_outer = np.linalg.solve(dense, rhs).reshape(nf, n_outer, 6, nl)
        # q_i = -W (U^T G_au q_a + L^T G_bl q_b), one mount type at a time
        q = np.zeros((nf, system.ndof, nl), dtype=complex)
        for k, n in enumerate(outer):
            q[:, 6 * n:6 * n + 6] = q_outer[:, k]
        q_inner = np.empty((len(inner), nf, 6, nl), dtype=complex)
        for ty in range(groups["count"]):
            x = per_type[ty]
            members = np.flatnonzero(groups["type_of"] == ty)
            at_a = np.einsum("mij,fmjl->mfil", plan["au"][members], q_outer[:, a[members]])
            value = -np.einsum("fij,mfjl->mfil", x["w_ut"], at_a)
            has_b = b[members] >= 0
            if has_b.any():
                with_b = members[has_b]
                at_b = np.einsum("mij,fmjl->mfil", plan["bl"][with_b], q_outer[:, b[with_b]])
                value[has_b] -= np.einsum("fij,mfjl->mfil", x["w_lt"], at_b)
            q_inner[members] = value
        q.reshape(nf, -1, 6, nl)[:, inner] = q_inner.transpose(1, 0, 2, 3)
        out[part] = _observe(observe, q)
    return out


def _condensed(system, freq, loads, observe):
    plan = _two_stage_plan(system)
    if plan is None:
        return _condensed_generic(system, freq, loads, observe)
    if not np.any(loads.reshape(*loads.shape[:-2], -1, 6, loads.shape[-1])[..., plan["inner"],
                                                                          :, :]):
        groups = _mount_groups(system, plan)
        if groups["count"] < len(plan["inner"]):  # worth it: some mounts are alike
            return _condensed_by_type(system, plan, groups, freq, loads, observe)
    inner, outer, a, b = plan["inner"], plan["outer"], plan["a"], plan["b"]
    n_inner, n_outer, nl = len(inner), len(outer), loads.shape[-1]
    has_b = b >= 0
    t = lambda m: np.swapaxes(m, -1, -2)  # noqa: E731  (complex symmetric: transpose)
    out = np.empty((len(freq), observe.shape[0], nl), dtype=complex)
    omega_all = angular(freq)
    chunk = max(1, CHUNK_ENTRIES // (n_inner * 6 * (24 + nl) + (6 * n_outer) ** 2))
    g_au, g_iu, g_il, g_bl = (plan[k][:, None] for k in ("au", "iu", "il", "bl"))
    for start in range(0, len(freq), chunk):
        part = slice(start, start + chunk)
        omega = omega_all[part]
        nf = len(omega)
        k_up = _stiffness_stack(plan["upper_types"], omega)
        k_low = _stiffness_stack(plan["lower_types"], omega)
        z_ii = t(g_iu) @ k_up @ g_iu + t(g_il) @ k_low @ g_il \
            - omega[None, :, None, None] ** 2 * plan["mass"][:, None]
        z_ia = t(g_iu) @ k_up @ g_au
        z_ib = t(g_il) @ k_low @ g_bl
        by_body = _loads_at(loads, part, nf).reshape(nf, -1, 6, nl)
        f_inner = by_body[:, inner].transpose(1, 0, 2, 3)  # (ni, nf, 6, nl)
        solved = np.linalg.solve(z_ii, np.concatenate([z_ia, z_ib, f_inner], axis=3))
        x_a, x_b, x_f = solved[..., :6], solved[..., 6:12], solved[..., 12:]
        z_ai, z_bi = t(z_ia), t(z_ib)
        schur = np.zeros((n_outer, n_outer, nf, 6, 6), dtype=complex)
        np.add.at(schur, (a, a), t(g_au) @ k_up @ g_au - z_ai @ x_a)
        np.add.at(schur, (a[has_b], b[has_b]), -(z_ai @ x_b)[has_b])
        np.add.at(schur, (b[has_b], a[has_b]), -(z_bi @ x_a)[has_b])
        np.add.at(schur, (b[has_b], b[has_b]),
                  (t(g_bl) @ k_low @ g_bl - z_bi @ x_b)[has_b])
        rhs = by_body[:, outer].transpose(1, 0, 2, 3).astype(complex)  # a copy
        np.add.at(rhs, a, -(z_ai @ x_f))
        np.add.at(rhs, b[has_b], -(z_bi @ x_f)[has_b])
        _add_outer(system, plan, omega, schur)
        dense = schur.transpose(2, 0, 3, 1, 4).reshape(nf, 6 * n_outer, 6 * n_outer)
        q_outer = np.linalg.solve(dense, rhs.transpose(1, 0, 2, 3).reshape(nf, 6 * n_outer, nl))
        q_outer = q_outer.reshape(nf, n_outer, 6, nl).transpose(1, 0, 2, 3)  # (no, nf, 6, nl)
        q_inner = x_f - x_a @ q_outer[a]
        q_inner[has_b] -= x_b[has_b] @ q_outer[b[has_b]]
        q = np.zeros((nf, system.ndof, nl), dtype=complex)
        for k, n in enumerate(outer):
            q[:, 6 * n:6 * n + 6] = q_outer[k]
        q.reshape(nf, -1, 6, nl)[:, inner] = q_inner.transpose(1, 0, 2, 3)
        out[part] = _observe(observe, q)
    return out


def _condensed_generic(system, freq, loads, observe):
    bodies = system.bodies
    inner = [n for n, b in enumerate(bodies) if b.intermediate_of is not None]
    outer = [n for n, b in enumerate(bodies) if b.intermediate_of is None]
    where = {n: k for k, n in enumerate(outer)}
    n_out = 6 * len(outer)
    ndof = system.ndof
    nl = loads.shape[-1]
    out = np.empty((len(freq), observe.shape[0], nl), dtype=complex)
    omega_all = angular(freq)
    # Memory per chunk: one 6x6 block per body pair and frequency, and the outer matrix.
    chunk = max(1, CHUNK_ENTRIES // max(36 * (len(bodies) + 2 * len(inner)), n_out**2))
    for start in range(0, len(freq), chunk):
        part = slice(start, start + chunk)
        omega = omega_all[part]
        nf = len(omega)
        blocks = _element_blocks(system, omega)
        schur = np.zeros((nf, n_out, n_out), dtype=complex)
        part_loads = _loads_at(loads, part, nf)
        rhs = part_loads[:, [6 * n + d for n in outer for d in range(6)]].copy()
        for (r, c), block in blocks.items():
            if r in where and c in where:
                schur[:, 6 * where[r]:6 * where[r] + 6, 6 * where[c]:6 * where[c] + 6] += block
        # Eliminate each intermediate mass: S -= Z_oi Z_ii^-1 Z_io, F_o -= Z_oi Z_ii^-1 F_i.
        eliminated = {}
        for i in inner:
            neighbours = [c for (r, c) in blocks if r == i and c != i]
            z_io = np.concatenate([blocks[i, c] for c in neighbours], axis=2)  # (nf, 6, 6k)
            f_i = part_loads[:, 6 * i:6 * i + 6]
            solved = np.linalg.solve(blocks[i, i], np.concatenate([z_io, f_i], axis=2))
            x_io, x_f = solved[..., :z_io.shape[2]], solved[..., z_io.shape[2]:]
            eliminated[i] = (neighbours, x_io, x_f)
            for a, c_a in enumerate(neighbours):
                rows = slice(6 * where[c_a], 6 * where[c_a] + 6)
                z_oi = blocks[c_a, i]
                rhs[:, rows] -= z_oi @ x_f
                for b, c_b in enumerate(neighbours):
                    cols = slice(6 * where[c_b], 6 * where[c_b] + 6)
                    schur[:, rows, cols] -= z_oi @ x_io[..., 6 * b:6 * b + 6]
        q_outer = np.linalg.solve(schur, rhs)                       # (nf, n_out, nloads)
        q = np.zeros((nf, ndof, nl), dtype=complex)
        for k, n in enumerate(outer):
            q[:, 6 * n:6 * n + 6] = q_outer[:, 6 * k:6 * k + 6]
        for i, (neighbours, x_io, x_f) in eliminated.items():
            q_neighbours = np.concatenate([q_outer[:, 6 * where[c]:6 * where[c] + 6]
                                           for c in neighbours], axis=1)
            q[:, 6 * i:6 * i + 6] = x_f - x_io @ q_neighbours
        out[part] = _observe(observe, q)
    return out
