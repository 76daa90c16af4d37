"""The one static solve, ``K u = f`` with the static stiffness: statics, shock's static
correction and the sensitivities of the static results all call :func:`solve_stiffness`.
"""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
import scipy.sparse.linalg
from numpy.typing import NDArray

from ..errors import AnalysisError, IllConditionedWarning
from .assembly import assemble
from .solvers import SPARSE_LIMIT, SPLU_OPTIONS, sparse_stiffness

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["solve_stiffness"]


def solve_stiffness(system: System, rhs: NDArray[np.float64]
                    ) -> tuple[NDArray[np.float64], str]:
    """``(K^-1 rhs, method)`` with the static stiffness ``K`` of ``system``.

    A dense symmetric solve (``method`` ``"dense symmetric"``), or for models of more
    than :data:`~vibiso.engine.solvers.SPARSE_LIMIT` DOFs a sparse LU of the sparse
    ``K`` (``"sparse LU"``).  ``rhs`` is ``(ndof,)`` or ``(ndof, ncolumns)``.

    Raises
    ------
    AnalysisError
        When ``K`` is numerically singular.  An ill-conditioned dense ``K`` gives an
        :class:`~vibiso.errors.IllConditionedWarning` instead.
    """
    singular = AnalysisError("no static equilibrium: the stiffness matrix is numerically "
                             "singular (its stiffnesses, or their lever arms, span more "
                             "orders of magnitude than double precision holds)")
    if system.ndof > SPARSE_LIMIT:
        stiffness = sparse_stiffness(system)
        try:
            lu = scipy.sparse.linalg.splu(stiffness.tocsc(), **SPLU_OPTIONS)
        except RuntimeError:
            raise singular from None
        return lu.solve(rhs), "sparse LU"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", scipy.linalg.LinAlgWarning)
        try:
            displacements = scipy.linalg.solve(assemble(system).stiffness, rhs, assume_a="sym")
        except np.linalg.LinAlgError:
            raise singular from None
    if any(issubclass(w.category, scipy.linalg.LinAlgWarning) for w in caught):
        warnings.warn(
            "the stiffness matrix is ill-conditioned (its stiffnesses, or their lever arms, "
            "span more orders of magnitude than double precision holds): the static "
            "displacements may have lost digits", IllConditionedWarning, stacklevel=3)
    return displacements, "dense symmetric"
