"""The model's shock cases: what a model file's ``[[shock]]`` entries describe, an
excitation (:mod:`vibiso.model.pulses`), its direction and the run's length, for
:func:`~vibiso.analysis.shock.case.run_shock_cases` to analyse."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ModelError, did_you_mean
from . import coerce
from .labels import DOF_NAMES
from .pulses import Pulse, Record

__all__ = ["ShockCase", "foundation_direction"]


def foundation_direction(direction: str | ArrayLike) -> NDArray[np.float64]:
    """``(6,)`` the foundation's acceleration per unit excitation.

    Parameters
    ----------
    direction : str or (3,) or (6,) array_like
        ``"x"``, ``"y"``, ``"z"`` (or ``"-z"`` ...; also ``"rx"`` ... for a
        rotation, rad/s^2 per m/s^2 of the excitation); three values: a
        translation along that direction (normalised); six values: a rigid
        6-DOF motion ``[ax, ay, az, alpha_x, alpha_y, alpha_z]`` per unit
        excitation, as given.
    """
    if isinstance(direction, str):
        name = direction.strip().lower()
        sign = -1.0 if name.startswith("-") else 1.0
        name = name.lstrip("+-")
        if name not in DOF_NAMES:
            raise ModelError(f"unknown direction {direction!r}{did_you_mean(name, DOF_NAMES)}; "
                             f"give one of {', '.join(DOF_NAMES)} (with - for the opposite "
                             "sense), or 3 values (a direction) or 6 (a rigid motion)",
                             key="direction")
        return sign * np.eye(6)[DOF_NAMES.index(name)]
    values = coerce.as_float_array(direction, "direction")
    if values.shape == (3,):
        norm = np.linalg.norm(values)
        if norm == 0:
            raise ModelError("the direction [0, 0, 0] has no sense; give a non-zero vector",
                             key="direction")
        return np.concatenate([values / norm, np.zeros(3)])
    if values.shape == (6,):
        if not np.any(values):
            raise ModelError("a rigid motion of all zeros does not excite the model",
                             key="direction")
        return values
    raise ModelError(f"expected a name ({', '.join(DOF_NAMES)}), 3 values or 6 values, got "
                     f"shape {values.shape}", key="direction")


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

    if TYPE_CHECKING:
        # What the constructor accepts; __post_init__ coerces to the stored types above.
        def __init__(self, name: str, excitation: Pulse | Record,
                     direction: str | ArrayLike = "z", about: ArrayLike = ...,
                     end_s: float | None = None, time_step_s: float | None = None) -> None: ...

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
