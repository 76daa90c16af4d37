"""A shock case: an excitation, its direction and the run's length, as a model file names it."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ...engine.modes import DENSE_LIMIT, Modes, solve_modes
from ...engine.plan import Plan, plan_for
from ...errors import ModelError
from ...model import coerce
from ...model.labels import DOF_NAMES
from .pulses import Pulse, Record
from .result import ShockResponse
from .transient import foundation_direction, shock_response

if TYPE_CHECKING:
    from ...model.system import System

__all__ = ["ShockCase", "run_shock_cases", "direction_label"]


def direction_label(direction: NDArray[np.float64]) -> str:
    """``"z"``, ``"-x"`` for a unit axis, else the six values."""
    nonzero = np.flatnonzero(direction)
    if len(nonzero) == 1 and abs(direction[nonzero[0]]) == 1:
        return ("-" if direction[nonzero[0]] < 0 else "") + DOF_NAMES[nonzero[0]]
    return "[" + ", ".join(f"{v:.4g}" for v in direction) + "]"


@dataclass(frozen=True, eq=False)
class ShockCase:
    """One foundation shock to analyse (a ``[[shock]]`` entry of the model file).

    Parameters
    ----------
    name : str
    excitation : Pulse or Record
    direction : str or (3,) or (6,) array_like
        See :func:`~vibiso.analysis.shock.transient.foundation_direction`;
        stored as the 6-vector.
    about : (3,) array_like
        The point a 6-DOF direction's rotations are about, m.
    end_s, time_step_s : float, optional
        When the run ends, and its step, s (defaults: :func:`shock_response`).
    """

    name: str
    excitation: Pulse | Record
    direction: str | NDArray[np.float64] = "z"
    about: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    end_s: float | None = None
    time_step_s: float | None = None

    def __post_init__(self) -> None:
        try:
            if not isinstance(self.name, str) or not self.name:
                raise ModelError(f"expected a non-empty name, got {self.name!r}", key="name")
            if not isinstance(self.excitation, (Pulse, Record)):
                raise ModelError(f"expected a Pulse or a Record, got "
                                 f"{type(self.excitation).__name__}", key="excitation")
            object.__setattr__(self, "direction", foundation_direction(self.direction))
            object.__setattr__(self, "about", coerce.as_vector(self.about, "about"))
            for key in ("end_s", "time_step_s"):
                if getattr(self, key) is not None:
                    object.__setattr__(self, key, coerce.as_scalar(
                        getattr(self, key), key, minimum=0.0, strict=True))
        except ModelError as err:
            raise err.located(element=f"shock case {self.name!r}") from None

    def run(self, system: System, *, method: str = "auto",
            modes: Modes | None = None) -> ShockResponse:
        """:func:`shock_response` of ``system`` to this case (``modes``: its modes, if
        already solved for)."""
        return shock_response(system, self.excitation, self.direction, about=self.about,
                              end_s=self.end_s, time_step_s=self.time_step_s,
                              method=method, modes=modes, name=self.name)


def run_shock_cases(system: System, *, method: str = "auto",
                    modes: Modes | None = None,
                    plan: Plan | None = None) -> tuple[ShockResponse, ...]:
    """The response to each of ``system.shock``, in order.

    Parameters
    ----------
    system : System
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
    if modes is None and system.shock and system.ndof <= DENSE_LIMIT:
        modes = solve_modes(system, plan=plan)
    return tuple(shock_response(system, case.excitation, case.direction, about=case.about,
                                end_s=case.end_s, time_step_s=case.time_step_s, method=method,
                                modes=modes, name=case.name, plan=plan)
                 for case in system.shock)
