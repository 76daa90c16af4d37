"""Natural frequencies, mode shapes and how the energy of each mode is shared.

The undamped problem ``K phi = w^2 M phi`` (the paper's eq. 66) is solved as a
symmetric-definite eigenproblem, so repeated frequencies (the two-stage
example's groups of six) come out with an M-orthonormal basis.

The rigid-body modes are not found from the eigenvalues: they are the motions
that meet no stiffness (:mod:`vibiso.engine.rigid`), removed exactly before
the elastic modes are solved for.  A dense eigen-solution loses relative
accuracy in a low mode as ``eps w_max^2 / w^2``; when the eigenvalues spread
over more than :data:`~vibiso.engine.eigen.SPREAD_LIMIT` (a light intermediate mass, stiffnesses
from 1 to 1e12 N/m), the elastic modes come instead from the singular values
of the stiffness square root (:func:`vibiso.engine.rigid.stiffness_root`),
accurate to ``eps w_max / w``.
"""

from __future__ import annotations

import math
import numbers
import warnings
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from ..errors import AnalysisError, RepeatedModeWarning, RigidBodyModeWarning, did_you_mean
from ..model.geometry import point_transfer
from ..model.labels import DOF_NAMES
from ..model.units import hertz
from .describe import describe_mode
from .eigen import Eigenpairs
from .plan import Plan, plan_for
from .rigid import (
    LDL_OPTIONS,
    negative_eigenvalues,
)

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["Modes", "solve_modes", "DENSE_LIMIT", "SPARSE_DEFAULT_MODES", "EffectiveMass",
           "effective_mass", "strain_energy"]



@dataclass(frozen=True, eq=False)
class Modes:
    """The modes of a system, ascending in frequency.

    Attributes
    ----------
    frequencies_hz : (nmodes,) ndarray
        Undamped natural frequencies; zero for rigid-body modes.
    shapes : (ndof, nmodes) ndarray
        Mass-normalised: ``shapes.T @ M @ shapes = I``.  Each shape's largest
        component is positive.
    kinetic_energy : (ndof, nmodes) ndarray
        Fraction of each mode's kinetic energy in each DOF,
        ``phi_j (M phi)_j``; every column sums to 1.  A DOF coupled to another
        of the same body by a product of inertia can hold a small negative share.
    body_energy : (nbodies, nmodes) ndarray
        The same summed over each body's six DOFs (never negative).
    dof_labels, body_names : tuple of str
    intermediate_bodies : tuple of str
        The bodies that are intermediate masses of two-stage isolators.
    method : str
        The eigen-solver that ran: ``"dense"``, ``"dense square-root"`` (the
        SVD of the stiffness square root, for widely spread eigenvalues) or
        ``"sparse shift-invert"``.
    nrigid : int
        How many of the modes are rigid-body modes (the first ``nrigid``).
    descriptions : tuple of str
        Plain-language description of each mode's dominant motion, built on
        first use.
    """

    frequencies_hz: NDArray[np.float64]
    shapes: NDArray[np.float64]
    kinetic_energy: NDArray[np.float64]
    body_energy: NDArray[np.float64]
    dof_labels: tuple[str, ...]
    body_names: tuple[str, ...]
    intermediate_bodies: tuple[str, ...] = ()
    method: str = "dense"
    nrigid: int = 0
    intermediate_of: tuple[str | None, ...] = field(default=(), repr=False)

    def __len__(self) -> int:
        return len(self.frequencies_hz)

    @cached_property
    def descriptions(self) -> tuple[str, ...]:
        """Plain-language description of each mode, built on first use
        (:func:`~vibiso.engine.describe.describe_mode`)."""
        bodies = tuple(zip(self.body_names, self.intermediate_of or (None,) * len(self.body_names)))
        return tuple(describe_mode(bodies, self.kinetic_energy[:, k], self.body_energy[:, k])
                     for k in range(len(self)))

    def dominant_dofs(self, mode: int, share: float = 0.1) -> list[tuple[str, float]]:
        """The DOFs holding at least ``share`` of mode ``mode``'s kinetic energy.

        Returns
        -------
        list of (label, fraction), largest first.
        """
        column = self.kinetic_energy[:, mode]
        order = np.argsort(-column)
        return [(self.dof_labels[j], float(column[j])) for j in order if column[j] >= share]

    def shape(self, mode: int, body: str) -> NDArray[np.float64]:
        """``(6,)`` motion of ``body`` in mode ``mode``, ordered x, y, z, rx, ry, rz."""
        if body not in self.body_names:
            known = ", ".join(f'"{name}"' for name in self.body_names)
            hint = did_you_mean(body, self.body_names) if isinstance(body, str) else ""
            raise AnalysisError(f"unknown body {body!r}{hint}; the bodies are {known}")
        n = self.body_names.index(body)
        return self.shapes[6 * n:6 * n + 6, mode]


#: Above this many DOFs the lowest modes are found by a sparse shift-invert
#: eigensolver instead of a dense one (also below it when ``n`` or ``fmax`` is given).
DENSE_LIMIT = 2000
#: Modes found by default on the sparse path.
SPARSE_DEFAULT_MODES = 30


def _check_count(n: object, ndof: int) -> int | None:
    if n is None:
        return None
    if isinstance(n, bool) or not isinstance(n, numbers.Integral):
        raise AnalysisError(f"n must be a whole number of modes, 1 to {ndof}, got {n!r}")
    count = int(n)
    if not 1 <= count <= ndof:
        raise AnalysisError(f"n must be 1 to {ndof} (the model's number of DOFs), got {n}; "
                            "leave n out for all of them")
    return count


def _check_frequency(value: object, key: str) -> float | None:
    if value is None:
        return None
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise AnalysisError(f"{key} must be a frequency in Hz, got {value!r}") from None
    if not math.isfinite(number) or number < 0:
        raise AnalysisError(f"{key} must be a finite frequency >= 0 Hz, got {value!r}")
    return number


def solve_modes(system: System, *, reference_hz: float | None = None, n: int | None = None,
                fmax: float | None = None, plan: Plan | None = None) -> Modes:
    """Natural frequencies and mass-normalised mode shapes of ``system``.

    Warns with :class:`~vibiso.errors.RigidBodyModeWarning` when the model has
    zero-frequency modes (a body or motion that meets no stiffness; see
    :mod:`vibiso.engine.rigid`).

    Parameters
    ----------
    system : System
    reference_hz : float, optional
        Frequency at which isolators with a frequency table take their
        stiffness; default their static stiffness.  Dense solver only.
    n : int, optional
        Only the ``n`` lowest modes, 1 to ``system.ndof``; more than the
        model has is an :class:`~vibiso.errors.AnalysisError`.
    fmax : float, optional
        Only the modes up to ``fmax`` Hz (finite, >= 0).  With ``n`` or
        ``fmax``, or more than :data:`DENSE_LIMIT` DOFs, a sparse shift-invert
        solver finds them (without ``n`` or ``fmax`` then the lowest
        :data:`SPARSE_DEFAULT_MODES`), unless they are all or nearly all of
        the model's modes, which the dense solver finds.
    plan : Plan, optional
        The solver plan of ``system`` (:class:`~vibiso.engine.plan.Plan`): its
        eigen-solution is kept there for the next analysis.

    Returns
    -------
    Modes
        Its ``method`` says which solver ran.
    """
    plan = plan_for(system, plan)
    n = _check_count(n, system.ndof)
    fmax = _check_frequency(fmax, "fmax")
    reference_hz = _check_frequency(reference_hz, "reference_hz")
    pairs, mass = None, None
    if system.ndof > DENSE_LIMIT or (reference_hz is None and (fmax is not None or (
            n is not None and n < system.ndof - 1))):
        if reference_hz is not None:
            raise AnalysisError(f"reference_hz goes with the dense solver, which takes at most "
                                f"{DENSE_LIMIT} DOFs; this model has {system.ndof}")
        pairs, mass = _sparse_modes(system, n, fmax, plan)
    if pairs is None:
        pairs, mass = plan.eigenpairs(reference_hz), plan.matrices.mass
    sparse = pairs.method == "sparse shift-invert"
    eigenvalues, shapes = pairs.eigenvalues, pairs.shapes
    if not sparse and (n is not None or fmax is not None):
        keep = np.ones(len(eigenvalues), dtype=bool)
        if fmax is not None:
            keep &= hertz(np.sqrt(eigenvalues)) <= fmax
        if n is not None:
            keep &= np.arange(len(keep)) < n
        eigenvalues, shapes = eigenvalues[keep], shapes[:, keep]
    if pairs.nrigid:
        warnings.warn(
            f"{pairs.nrigid} rigid-body (zero-frequency) mode(s): some motion meets no "
            f"spring: {pairs.rigid.summary()}", RigidBodyModeWarning, stacklevel=3)
    return _modes(system, eigenvalues, shapes, mass, pairs.method,
                  min(pairs.nrigid, len(eigenvalues)))


def _sparse_modes(system: System, n: int | None, fmax: float | None, plan: Plan):
    """``(Eigenpairs, sparse mass)``: the lowest modes by shift-invert Lanczos on the
    sparse matrices; ``(None, None)`` when ``fmax`` takes in (nearly) every mode of a
    model small enough for the dense solver."""
    from scipy.sparse.linalg import ArpackError, eigsh

    mass, stiffness = plan.sparse.mass, plan.sparse.stiffness
    rigid = plan.rigid
    nrigid = len(rigid)
    limit = system.ndof - 1
    count = min(n or SPARSE_DEFAULT_MODES, limit)
    # Shift below zero so that K - sigma M is positive definite even with rigid modes.
    sigma = -1e-6 * abs(stiffness.diagonal()).max() / max(mass.diagonal().max(), 1e-300) - 1.0
    while True:
        # A fixed start, so that a model's modes are the same from run to run (ARPACK's
        # own start is random).
        start = np.random.default_rng(0).standard_normal(system.ndof)
        try:
            eigenvalues, shapes = eigsh(stiffness, k=count, M=mass, sigma=sigma, which="LM",
                                        v0=start)
        except ArpackError:
            # Many converged copies of one frequency can leave ARPACK no shift to apply
            # (its error 3); more Lanczos vectors give it room, else the dense solver.
            try:
                eigenvalues, shapes = eigsh(
                    stiffness, k=count, M=mass, sigma=sigma, which="LM", v0=start,
                    ncv=min(system.ndof, max(4 * count + 1, count + 64)))
            except ArpackError as err:
                if system.ndof <= DENSE_LIMIT:
                    return None, None
                raise AnalysisError(f"the sparse eigen-solution failed ({err}); ask for "
                                    "fewer modes (n or fmax)") from None
        order = np.argsort(eigenvalues)
        eigenvalues, shapes = eigenvalues[order], shapes[:, order]
        eigenvalues, shapes = _complete(stiffness, mass, sigma, eigenvalues, shapes)
        top = hertz(np.sqrt(max(eigenvalues[-1], 0.0)))
        if fmax is None or top > fmax:
            break
        if count >= limit:  # the highest mode could still be below fmax
            if system.ndof <= DENSE_LIMIT:
                return None, None
            raise AnalysisError(f"fmax = {fmax:g} Hz is above all but the highest of the "
                                f"model's {system.ndof} modes, which the sparse solver cannot "
                                "reach; give a lower fmax or n")
        count = min(2 * count, limit)
    # The rigid-body modes are known exactly: they replace the lowest nrigid pairs.
    found = min(nrigid, len(eigenvalues))
    eigenvalues[:found] = 0.0
    shapes[:, :found] = rigid.basis[:, :found]
    if fmax is not None:
        keep = hertz(np.sqrt(np.clip(eigenvalues, 0, None))) <= fmax
        if n is not None:
            keep &= np.arange(len(keep)) < n
        eigenvalues, shapes = eigenvalues[keep], shapes[:, keep]
    # M-normalise (eigsh returns them so already, up to rounding).
    shapes = shapes / np.sqrt(np.einsum("ik,ik->k", shapes, mass @ shapes))
    return Eigenpairs(eigenvalues=eigenvalues, shapes=shapes, nrigid=nrigid,
                      method="sparse shift-invert", rigid=rigid), mass


#: Eigenvalues within this relative distance below the highest one found count as its
#: copies in the completeness check of the sparse solution (:func:`_complete`).
CLUSTER_GAP = 1e-6
#: The most block re-solves :func:`_complete` makes before it gives up.
COMPLETION_ROUNDS = 8


def _complete(stiffness, mass, sigma: float, eigenvalues, shapes):
    """The lowest ``len(eigenvalues)`` eigenpairs, with the copies of a repeated eigenvalue
    that shift-invert Lanczos can miss found again.

    Lanczos from one starting vector sees one direction of a repeated eigenvalue's
    space; rounding lets it find some copies, not all (61 identical two-stage mounts
    gave 21 of 61).  Sylvester's law of inertia counts the eigenvalues below a shift
    exactly (:func:`~vibiso.engine.rigid.negative_eigenvalues` of ``K - shift M``).
    While fewer were found below ``(1 - CLUSTER_GAP)`` times the highest one found
    than there are, a block method (LOBPCG, whose block holds every copy of a repeated
    eigenvalue at once) preconditioned by ``(K - sigma M)^-1`` finds the lowest pairs
    M-orthogonal to those found, and the lowest of the union are kept.
    """
    from scipy.sparse.linalg import LinearOperator, lobpcg, splu

    want, ndof = len(eigenvalues), stiffness.shape[0]
    precondition = None
    rng = np.random.default_rng(0)
    for _ in range(COMPLETION_ROUNDS):
        cut = eigenvalues[-1] * (1 - CLUSTER_GAP)
        if cut <= 0:
            return eigenvalues, shapes
        below = negative_eigenvalues((stiffness - cut * mass).tocsc())
        missing = (below or 0) - int(np.sum(eigenvalues < cut))
        if below is None or missing <= 0:
            return eigenvalues, shapes
        block = min(missing + 4, (ndof - shapes.shape[1]) // 5)
        if block < 1:
            break
        if precondition is None:
            lu = splu((stiffness - sigma * mass).tocsc(), **LDL_OPTIONS)
            precondition = LinearOperator(
                (ndof, ndof), dtype=float,
                matvec=lambda x, lu=lu: lu.solve(np.asarray(x, float).ravel()),
                matmat=lambda x, lu=lu: lu.solve(np.asarray(x, float)))
        with warnings.catch_warnings():
            # lobpcg's "did not converge" and its ill-conditioned Gram matrices near
            # convergence: the inertia count above judges the result, not these
            warnings.simplefilter("ignore", UserWarning)
            warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
            more, vectors = lobpcg(stiffness, rng.standard_normal((ndof, block)), B=mass,
                                   M=precondition, Y=shapes, largest=False, tol=1e-7,
                                   maxiter=60)
        eigenvalues = np.concatenate([eigenvalues, more])
        shapes = np.hstack([shapes, vectors])
        order = np.argsort(eigenvalues)[:want]
        eigenvalues, shapes = eigenvalues[order], shapes[:, order]
    warnings.warn(f"the sparse eigen-solution may still miss copies of a repeated natural "
                  f"frequency near {hertz(np.sqrt(max(eigenvalues[-1], 0.0))):.6g} Hz; solve "
                  "with the dense solver (fewer than DENSE_LIMIT DOFs, no n or fmax) to be "
                  "sure", RepeatedModeWarning, stacklevel=4)
    return eigenvalues, shapes


def _modes(system: System, eigenvalues, shapes, mass, method: str, nrigid: int) -> Modes:
    """Modes from eigenpairs: signs and energies (descriptions are built when asked)."""
    # A deterministic sign: each shape's largest component is positive.
    peak = np.argmax(np.abs(shapes), axis=0)
    shapes = shapes * np.sign(shapes[peak, np.arange(shapes.shape[1])])
    energy = shapes * (mass @ shapes)  # columns sum to phi^T M phi = 1
    nbodies = len(system.bodies)
    body_energy = energy.reshape(nbodies, len(DOF_NAMES), -1).sum(axis=1)
    frequencies = hertz(np.sqrt(np.clip(eigenvalues, 0.0, None)))
    return Modes(frequencies_hz=frequencies, shapes=shapes, kinetic_energy=energy,
                 body_energy=body_energy, dof_labels=system.dof_labels,
                 body_names=tuple(b.name for b in system.bodies),
                 intermediate_bodies=tuple(b.name for b in system.bodies if b.intermediate_of),
                 method=method, nrigid=nrigid,
                 intermediate_of=tuple(b.intermediate_of for b in system.bodies))


@dataclass(frozen=True, eq=False)
class EffectiveMass:
    """Effective modal masses for base motion along and about the global axes.

    Mode last, as :attr:`Modes.shapes` (``(ndof, nmodes)``): row ``j`` is the
    direction x, y, z, rx, ry, rz and column ``k`` the mode.

    Attributes
    ----------
    masses : (6, nmodes) ndarray
        kg for x, y, z; kg m^2 for rx, ry, rz about :attr:`about`.
    totals : (6,) ndarray
        What each row sums to over all modes of a model without
        rigid-body modes: the total mass, and the total rotary inertia about
        :attr:`about` (bodies' own inertias plus their parallel-axis terms).
    about : (3,) ndarray
        The reference point of the rotations.
    method : str
        The eigen-solver path of the modes it was computed from (``Modes.method``).
    """

    masses: NDArray[np.float64]
    totals: NDArray[np.float64]
    about: NDArray[np.float64]
    method: str

    @property
    def mass_fractions(self) -> NDArray[np.float64]:
        """``(6, nmodes)`` each mode's effective mass as a fraction of the total."""
        return self.masses / self.totals[:, None]


def effective_mass(system: System, modes: Modes | None = None, *,
                   about: NDArray[np.float64] | None = None,
                   plan: Plan | None = None) -> EffectiveMass:
    """Effective modal masses of ``modes`` for base motion in the six directions.

    The base-motion influence vectors ``R`` (ndof, 6) move every body rigidly
    with a unit translation or rotation of the foundation about ``about``;
    mode k's participation is ``phi_k^T M R`` and its effective mass the
    square of that (shapes are mass-normalised).

    Parameters
    ----------
    system : System
    modes : Modes, optional
        The system's modes (all of them, for the sums to reach the totals);
        by default ``solve_modes(system)``.
    about : (3,) array_like, optional
        Reference point for the rotations; default the system's CoG.
    plan : Plan, optional
        The solver plan of ``system``, which holds its mass matrix.
    """
    plan = plan_for(system, plan)
    modes = solve_modes(system, plan=plan) if modes is None else modes
    mats = plan.matrices
    bodies = system.bodies
    if about is None:
        about = np.asarray(sum(b.mass * b.cog for b in bodies) / system.total_mass)
    about = np.asarray(about, dtype=float)
    influence = np.vstack([point_transfer(b.cog - about) for b in bodies])
    participation = modes.shapes.T @ mats.mass @ influence
    totals = np.diag(influence.T @ mats.mass @ influence).copy()
    return EffectiveMass(masses=(participation**2).T, totals=totals, about=about,
                         method=modes.method)


def strain_energy(system: System, modes: Modes | None = None, *,
                  plan: Plan | None = None) -> NDArray[np.float64]:
    """``(nisolators, nmodes)`` share of each mode's strain energy in each isolator.

    Each column sums to 1 for a mode with non-zero frequency (the isolators'
    energies ``d^T K_e d / 2`` add up to the mode's ``omega^2 / 2``); a
    rigid-body mode's column is zero.  ``modes`` default to ``solve_modes(system)``.
    """
    plan = plan_for(system, plan)
    modes = solve_modes(system, plan=plan) if modes is None else modes
    energy = np.empty((len(system.isolators), len(modes)))
    columns, local = plan.element_maps
    for n, iso in enumerate(system.isolators):
        on = columns[n] >= 0
        d = local[n][:, on] @ modes.shapes[columns[n][on]]
        energy[n] = np.einsum("ik,ij,jk->k", d, iso.stiffness, d)
    total = energy.sum(axis=0)
    return np.divide(energy, total, out=np.zeros_like(energy), where=total > 0)
