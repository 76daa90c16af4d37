"""The solver plan: what the analyses of one System share, computed once and held.

A :class:`~vibiso.model.system.System` is a frozen value and nothing is ever
written into it.  What several analyses of it need (the assembled matrices,
the eigen-solution, factorisations, ...) is held instead by a :class:`Plan`,
which the caller creates and passes on (``frf(system, ..., plan=plan)``), as
scipy's ``splu`` returns a factorisation that the caller holds and reuses.
Every public analysis takes ``plan=None`` and starts with
``plan = plan_for(system, plan)``.

The plan also chooses the frequency-response path for ``method="auto"`` by
estimated cost (:meth:`Plan.costs`); the rules that are about accuracy rather
than cost live in :func:`vibiso.engine.solvers.choose_method`.
"""

from __future__ import annotations

import warnings
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg
from numpy.typing import NDArray

from ..errors import AnalysisError, IllConditionedWarning
from . import eigen  # the module: a patched eigen.solve_eigenpairs is the one called
from .assembly import Matrices, SparseMatrices, assemble
from .condensed import condensable, mount_groups, two_stage_plan
from .elements import MountTypes, deflection_map, element_maps, element_points, mount_types
from .rigid import rigid_motions

if TYPE_CHECKING:
    from ..model.system import System
    from .eigen import Eigenpairs

__all__ = ["Plan", "plan_for", "SPLU_OPTIONS", "SPARSE_OVERHEAD", "SPARSE_MIN_DOF",
           "DEFAULT_NFREQ"]

#: The fixed cost of one sparse LU call (building ``Z(w)`` as CSC, SuperLU's set-up), in
#: flop-equivalents: what keeps small models on the dense paths, where BLAS wins.
SPARSE_OVERHEAD = 2e6
#: Below this many DOFs the sparse path is not costed (its overhead always loses).
SPARSE_MIN_DOF = 200
#: SuperLU options for the symmetric ``Z(w)`` (complex symmetric, the structure a body
#: graph): a minimum-degree ordering of ``Z + Z^T`` and diagonal pivots unless one is
#: below a tenth of its column's largest entry (threshold partial pivoting, so the
#: factorisation stays stable).  On the 6,000-DOF grid this fills 0.7 M entries against
#: COLAMD's 1.3 M and factorises some 30x faster.
SPLU_OPTIONS = {"permc_spec": "MMD_AT_PLUS_A", "diag_pivot_thresh": 0.1,
                "options": {"SymmetricMode": True}}
#: Relative size of off-diagonal modal damping below which damping is proportional.
PROPORTIONAL_TOLERANCE = 1e-10
#: Largest deviation of the complex modes from M-orthonormality that is accepted; a
#: worse basis (nearly repeated eigenvalues) loses digits, so the path is not used.
COMPLEX_BASIS_TOLERANCE = 1e-12
#: Above this share of non-zeros in ``K`` the sparse path is not costed (nor factorised).
SPARSE_MAX_DENSITY = 0.2
#: The shortest grid the cost is estimated for (and the one assumed without frequencies):
#: a plan serves sweeps run in chunks and several analyses, which share its
#: eigen-solution, so a short grid is costed as part of a longer one.  It also keeps the
#: path, and so the last bit of every number, the same however a sweep is chunked.
DEFAULT_NFREQ = 200
#: The sparse path's work per isolator with a frequency table and per frequency, in
#: flop-equivalents: it rebuilds ``Z(w)`` one frequency at a time, updating each tabled
#: isolator's block (the dense paths batch it over the grid, the condensed path over a
#: mount type). Measured on P3 (100 lower mounts): about 0.1 ms each, 1e6 flops at the
#: dense paths' rate.
SPARSE_TABLED = 1e6
#: A complex flop is about four real ones.
_COMPLEX = 4.0


class Plan:
    """What the analyses of one :class:`~vibiso.model.system.System` share.

    Every piece is computed on first use and kept here, never in the System
    (which therefore pickles to the same bytes before and after it is analysed).

    Attributes
    ----------
    system : System
        The model this plan is for.
    matrices : Matrices
        The assembled dense matrices (:func:`~vibiso.engine.assembly.assemble`).
    sparse : SparseMatrices
        The same as scipy CSR (:func:`~vibiso.engine.assembly.assemble` with ``sparse=True``).
    element_maps, element_points : tuple of ndarray
        The batched element maps and isolator points (:mod:`vibiso.engine.elements`).
    mount_types : MountTypes
        The isolators grouped by mount type.
    observe_all : scipy.sparse.csr_matrix
        The output map "every DOF, then every isolator's local deflection".
    rigid : RigidMotions
        The rigid-body motions (:func:`~vibiso.engine.rigid.rigid_motions`).
    two_stage, groups : dict or None
        The condensed path's two-stage plan and its mount groups.
    eigenpairs(reference_hz) : Eigenpairs
        The dense eigen-solution, one per ``reference_hz`` (a method: keyed).
    modal_basis, complex_basis : tuple or None
        The real modal basis with the modal damping (None when the damping is not
        proportional) and the complex modes of ``(K + iD, M)`` (None when they are
        not M-orthonormal).
    static_factor : scipy.sparse.linalg.SuperLU or None
        The sparse LU of the static stiffness (:meth:`solve_static` uses it).
    sparse_fill : int
        Entries of the sparse LU factors of the matrices' pattern (measured once):
        the cost model's measure of a sparse solve.
    decisions : list of str
        What ``method="auto"`` chose in this plan and why, one line per choice.
    eigen_solutions : int
        How many dense eigen-solutions this plan has computed.
    """

    def __init__(self, system: System) -> None:
        self.system = system
        self._eigenpairs: dict[float | None, Eigenpairs] = {}
        self.decisions: list[str] = []
        self.eigen_solutions = 0

    def __repr__(self) -> str:
        held = [name for name in ("matrices", "sparse", "modal_basis", "complex_basis",
                                  "two_stage") if name in self.__dict__]
        return (f"Plan({self.system.ndof} DOF; holds {', '.join(held) or 'nothing yet'}; "
                f"{len(self._eigenpairs)} eigen-solution(s))")

    # ----- assembled matrices and element data
    @cached_property
    def matrices(self) -> Matrices:
        return assemble(self.system, maps=self.element_maps)

    @cached_property
    def sparse(self) -> SparseMatrices:
        return assemble(self.system, sparse=True, maps=self.element_maps)

    @cached_property
    def element_maps(self) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        return element_maps(self.system, self.element_points)

    @cached_property
    def element_points(self) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        return element_points(self.system)

    @cached_property
    def mount_types(self) -> MountTypes:
        return mount_types(self.system.isolators)

    @cached_property
    def observe_all(self) -> scipy.sparse.csr_matrix:
        system = self.system
        return scipy.sparse.vstack([
            scipy.sparse.identity(system.ndof, format="csr"),
            deflection_map(system, system.isolators, maps=self.element_maps)]).tocsr()

    @cached_property
    def rigid(self):
        """The rigid-body motions (:func:`~vibiso.engine.rigid.rigid_motions`)."""
        return rigid_motions(self.system, maps=self.element_maps, points=self.element_points)

    # ----- the condensed path
    @cached_property
    def two_stage(self) -> dict | None:
        return two_stage_plan(self.system, self.element_maps)

    @cached_property
    def groups(self) -> dict | None:
        return None if self.two_stage is None else mount_groups(self.system, self.two_stage)

    # ----- eigen-solutions and modal bases
    def eigenpairs(self, reference_hz: float | None = None):
        """The dense eigenpairs of ``(K, M)`` (an :class:`~vibiso.engine.eigen.Eigenpairs`
        from :func:`~vibiso.engine.eigen.solve_eigenpairs`), once per ``reference_hz``."""
        if reference_hz not in self._eigenpairs:
            self._eigenpairs[reference_hz] = eigen.solve_eigenpairs(
                self.system, reference_hz, matrices=self.matrices, rigid=self.rigid)
            self.eigen_solutions += 1
        return self._eigenpairs[reference_hz]

    def has_eigenpairs(self, reference_hz: float | None = None) -> bool:
        return reference_hz in self._eigenpairs

    @cached_property
    def modal_basis(self):
        return modal_basis(self)

    @cached_property
    def complex_basis(self):
        return complex_basis(self)

    # ----- statics
    def solve_static(self, rhs: NDArray[np.float64]) -> tuple[NDArray[np.float64], str]:
        """``(K^-1 rhs, method)`` with the static stiffness: a sparse LU of the sparse
        ``K`` (``"sparse LU"``, factorised once and kept) or a dense symmetric solve
        (``"dense symmetric"``), whichever :meth:`static_method` estimates cheaper."""
        singular = AnalysisError("no static equilibrium: the stiffness matrix is numerically "
                                 "singular (its stiffnesses, or their lever arms, span more "
                                 "orders of magnitude than double precision holds)")
        if self.static_method() == "sparse LU":
            if self.static_factor is None:
                raise singular
            return self.static_factor.solve(np.asarray(rhs, dtype=float)), "sparse LU"
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", scipy.linalg.LinAlgWarning)
            try:
                displacements = scipy.linalg.solve(self.matrices.stiffness, rhs, assume_a="sym")
            except np.linalg.LinAlgError:
                raise singular from None
        if any(issubclass(w.category, scipy.linalg.LinAlgWarning) for w in caught):
            warnings.warn(
                "the stiffness matrix is ill-conditioned (its stiffnesses, or their lever "
                "arms, span more orders of magnitude than double precision holds): the static "
                "displacements may have lost digits", IllConditionedWarning, stacklevel=4)
        return displacements, "dense symmetric"

    def static_method(self, nrhs: int = 1) -> str:
        """``"sparse LU"`` or ``"dense symmetric"``, by estimated cost (real arithmetic)."""
        n = self.system.ndof
        dense = n**3 / 3 + n**2 * nrhs
        sparse = self._sparse_solve_cost(nrhs, complex_=False)
        return "sparse LU" if sparse < dense else "dense symmetric"

    @cached_property
    def static_factor(self):
        """The sparse LU (``scipy.sparse.linalg.splu``) of the static stiffness, or None
        when it is exactly singular."""
        try:
            return scipy.sparse.linalg.splu(self.sparse.stiffness.tocsc(), **SPLU_OPTIONS)
        except RuntimeError:
            return None

    # ----- the cost model
    @cached_property
    def sparse_fill(self) -> int:
        """Entries of the sparse LU factors (beyond the diagonal's), measured once: from
        the static stiffness's factorisation (:attr:`static_factor`, kept for statics),
        or, if that is singular, from one of a matrix with the pattern of the matrices.
        The mass only adds 6x6 blocks on the diagonal, inside the stiffness's pattern
        for a body with an isolator, so ``Z(w)`` fills as ``K`` does."""
        if self.static_factor is not None:
            return int(self.static_factor.L.nnz + self.static_factor.U.nnz - self.system.ndof)
        mats = self.sparse
        pattern = abs(mats.stiffness) + abs(mats.damping) + abs(mats.mass)
        pattern = (pattern != 0).astype(float)
        n = pattern.shape[0]
        rows = np.asarray(pattern.sum(axis=1)).ravel()
        # diagonally dominant: a valid (pivot-free) factorisation with the same pattern
        lu = scipy.sparse.linalg.splu(
            (pattern + scipy.sparse.diags(rows + 1.0)).tocsc(), **SPLU_OPTIONS)
        return int(lu.L.nnz + lu.U.nnz - n)

    def _sparse_solve_cost(self, nrhs: int, complex_: bool = True) -> float:
        n = self.system.ndof
        if n < SPARSE_MIN_DOF or self.sparse.stiffness.nnz > SPARSE_MAX_DENSITY * n * n:
            return np.inf
        fill = self.sparse_fill
        # a sparse LU's work is about the sum of its column counts squared: fill^2 / n
        factor = fill**2 / n + 2.0 * fill * nrhs
        return (_COMPLEX if complex_ else 1.0) * factor + SPARSE_OVERHEAD

    def costs(self, nfreq: int | None, nout: int, nin: int,
              reference_hz: float | None = None) -> dict[str, float]:
        """Estimated flop-equivalents of each frequency-response path eligible by structure
        for ``nfreq`` frequencies (at least :data:`DEFAULT_NFREQ`), ``nout`` outputs and
        ``nin`` loads.

        A dense eigen-solution is ~10 n^3 (plus ~4 n^3 for the modal damping), a dense
        solve per frequency ~n^3/3 + n^2 nin, a sparse LU per frequency ~fill^2 / n
        (:attr:`sparse_fill`) and :data:`SPARSE_TABLED` per tabled isolator, modal
        superposition ~nfreq nmodes (nout + 1) nin once the
        eigen-solution is in hand, the condensed path ~12 6x6 products per intermediate
        mass and a dense solve of the ordinary bodies per frequency.
        """
        system = self.system
        n = system.ndof
        nf = DEFAULT_NFREQ if nfreq is None else max(int(nfreq), DEFAULT_NFREQ)
        out: dict[str, float] = {}
        # every path ends with the outputs, nout x nin at each frequency from n (or nmodes)
        # values: the same work whichever path, so it does not tilt the choice
        output = 2.0 * nf * n * nout * nin
        out["direct"] = nf * _COMPLEX * (n**3 / 3 + n**2 * nin) + output
        ntabled = sum(iso.table is not None for iso in system.isolators)
        out["sparse"] = nf * (self._sparse_solve_cost(nin) + SPARSE_TABLED * ntabled) + output
        if not ntabled:
            eigen = 0.0 if self.has_eigenpairs(reference_hz) else 10.0 * n**3
            basis = 0.0 if "modal_basis" in self.__dict__ else 4.0 * n**3
            # the modal weights of each load, the products with the outputs, and the
            # projections of the loads and the output map on the modes (once)
            superpose = _COMPLEX * nf * n * nin + output + 2.0 * n * n * (nout + nin)
            out["modal"] = eigen + basis + superpose
            viscous = np.any(self.matrices.damping) if "matrices" in self.__dict__ \
                else self.sparse.damping.count_nonzero() > 0  # no dense assembly to ask
            if not viscous:
                complex_eigen = 0.0 if "complex_basis" in self.__dict__ else 100.0 * n**3
                out["complex-modal"] = complex_eigen + superpose + 2.0 * n * n * (nout + nin)
        intermediate = [b for b in system.bodies if b.intermediate_of is not None]
        if 6 * len(intermediate) >= n / 2 and condensable(system):
            outer = 6 * (len(system.bodies) - len(intermediate))
            # per intermediate mass and frequency some dozen 6x6 products and an inverse
            out["condensed"] = nf * _COMPLEX * (len(intermediate) * 12 * 216 + outer**3 / 3
                                                + outer**2 * nin) + output
        return out


def modal_basis(plan: Plan):
    """Real modes and the modal damping, if the damping is proportional (else None);
    :attr:`Plan.modal_basis` holds it."""
    mats = plan.matrices
    pairs = plan.eigenpairs()
    eigenvalues, shapes = pairs.eigenvalues, pairs.shapes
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


def complex_basis(plan: Plan):
    """The complex modes of ``(K + iD, M)``, M-orthonormal, or None;
    :attr:`Plan.complex_basis` holds it."""
    mats = plan.matrices
    eigenvalues, shapes = scipy.linalg.eig(mats.stiffness + 1j * mats.structural, mats.mass)
    norms = np.sqrt(np.einsum("ik,ij,jk->k", shapes, mats.mass, shapes))
    if np.any(norms == 0):
        return None
    shapes = shapes / norms
    gram = shapes.T @ mats.mass @ shapes
    if np.abs(gram - np.eye(len(gram))).max() > COMPLEX_BASIS_TOLERANCE:
        return None  # (nearly) repeated eigenvalues: the basis is ill-conditioned
    return eigenvalues, shapes


def plan_for(system: System, plan: Plan | None = None) -> Plan:
    """``plan`` (checked to be ``system``'s) or a new :class:`Plan` for ``system``."""
    if plan is None:
        return Plan(system)
    if not isinstance(plan, Plan):
        raise AnalysisError(f"plan must be a vibiso Plan, got {type(plan).__name__}")
    if plan.system is not system:
        raise AnalysisError("this plan is for another System: a plan holds one model's "
                            "matrices and modes; make one with Plan(system) for each model")
    return plan
