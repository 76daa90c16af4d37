"""The model's shock cases analysed: the response to each ``[[shock]]`` entry of a model
file (the cases themselves are values, :class:`vibiso.model.shock.ShockCase`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ...engine.modes import DENSE_LIMIT, Modes, solve_modes
from ...engine.plan import Plan, plan_for
from ...model.labels import DOF_NAMES
from .result import ShockResponse
from .transient import shock_response

if TYPE_CHECKING:
    from collections.abc import Sequence

    from ...model.shock import ShockCase
    from ...model.system import System

__all__ = ["run_shock_cases", "direction_label"]


def direction_label(direction: NDArray[np.float64]) -> str:
    """``"z"``, ``"-x"`` for a unit axis, else the six values."""
    nonzero = np.flatnonzero(direction)
    if len(nonzero) == 1 and abs(direction[nonzero[0]]) == 1:
        return ("-" if direction[nonzero[0]] < 0 else "") + DOF_NAMES[nonzero[0]]
    return "[" + ", ".join(f"{v:.4g}" for v in direction) + "]"


def run_shock_cases(system: System, *, cases: Sequence[ShockCase] | None = None,
                    method: str = "auto", modes: Modes | None = None,
                    plan: Plan | None = None) -> tuple[ShockResponse, ...]:
    """The response to each of ``system.shock`` (or of ``cases``), in order:
    :func:`~vibiso.analysis.shock.transient.shock_response` of each case's excitation,
    direction, ``about``, ``end_s`` and ``time_step_s``, named after the case.

    Parameters
    ----------
    system : System
    cases : sequence of ShockCase, optional
        The cases to run instead of the model's own ``system.shock``.
    method : {"auto", "modal", "direct"}
    modes : Modes, optional
        The system's modes, if already solved for; by default one eigen-solution
        serves every case (all the modes up to DENSE_LIMIT DOFs; a larger model's
        basis depends on each pulse).

    Returns
    -------
    tuple of ShockResponse
    """
    plan = plan_for(system, plan)
    cases = system.shock if cases is None else tuple(cases)
    if modes is None and cases and system.ndof <= DENSE_LIMIT:
        modes = solve_modes(system, plan=plan)
    return tuple(shock_response(system, case.excitation, case.direction, about=case.about,
                                end_s=case.end_s, time_step_s=case.time_step_s, method=method,
                                modes=modes, name=case.name, plan=plan)
                 for case in cases)
