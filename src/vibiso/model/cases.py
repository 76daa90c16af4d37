"""The model's load cases and forcing entries: what a model file's ``[[load_cases]]``
and ``[[forcing]]`` describe, for :func:`~vibiso.analysis.static.solve_static` and
:func:`~vibiso.analysis.forcing.check_forcing` to analyse."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ModelError
from . import coerce

__all__ = ["LoadCase", "Forcing", "DEFAULT_BAND"]

#: Frequency ratios (forcing / natural) inside which a resonance is flagged.
DEFAULT_BAND = (1 / np.sqrt(2), np.sqrt(2))


@dataclass(frozen=True, eq=False)
class LoadCase:
    """A quasi-static load case, applied on top of gravity.

    Parameters
    ----------
    name : str
    acceleration : (3,) array_like
        An extra acceleration field (m/s^2) acting on every body like gravity
        does (each body feels ``m * acceleration`` at its CoG): e.g. a ship's
        3 g lateral design load is ``[0, 3 * 9.81, 0]``.
    loads : mapping of str to float
        Constant loads at body CoGs, ``{"machine.Mx": 2.5e3}`` (N, N m): a
        reaction torque, say.
    gravity : bool
        Whether the case includes the model's gravity (default True).
    """

    name: str
    acceleration: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    loads: Mapping[str, float] = field(default_factory=dict)
    gravity: bool = True

    if TYPE_CHECKING:
        # What the constructor accepts; __post_init__ coerces to the stored types above.
        def __init__(self, name: str, acceleration: ArrayLike = ...,
                     loads: Mapping[str, float] = ..., gravity: bool = True) -> None: ...

    def __post_init__(self) -> None:
        try:
            if not isinstance(self.name, str) or not self.name:
                raise ModelError(f"expected a non-empty name, got {self.name!r}", key="name")
            object.__setattr__(self, "acceleration",
                               coerce.as_vector(self.acceleration, "acceleration"))
            object.__setattr__(self, "loads", {
                str(label): coerce.as_scalar(value, f"loads.{label}")
                for label, value in dict(self.loads).items()})
        except ModelError as err:
            raise err.located(element=f'load case "{self.name}"') from None


@dataclass(frozen=True, eq=False)
class Forcing:
    """A forcing frequency of the machine and the load it applies.

    Parameters
    ----------
    name : str
    frequency_hz : float
        > 0.  From a shaft speed: ``rpm * order / 60``.
    input : str or mapping of str to complex
        A load label such as ``"machine.Fz"``, or a load case of labels with
        complex amplitudes (a moment and a force in phase, say).
    amplitude : float
        Scales ``input`` (N or N m); default 1.
    band : (2,) array_like
        Frequency ratios (forcing / natural) that count as near resonance.
    """

    name: str
    frequency_hz: float
    input: str | Mapping[str, complex]
    amplitude: float = 1.0
    band: tuple[float, float] = DEFAULT_BAND

    if TYPE_CHECKING:
        # What the constructor accepts; __post_init__ coerces to the stored types above.
        def __init__(self, name: str, frequency_hz: float, input: str | Mapping[str, complex],
                     amplitude: float = 1.0, band: ArrayLike = DEFAULT_BAND) -> None: ...

    def __post_init__(self) -> None:
        try:
            object.__setattr__(self, "frequency_hz", coerce.as_scalar(
                self.frequency_hz, "frequency_hz", minimum=0.0, strict=True))
            object.__setattr__(self, "amplitude", coerce.as_scalar(self.amplitude, "amplitude"))
            band = coerce.as_vector(self.band, "band", length=2)
            if not 0 < band[0] < 1 < band[1]:
                raise ModelError("expected [low, high] with 0 < low < 1 < high, got "
                                 f"{band.tolist()}", key="band")
            object.__setattr__(self, "band", (float(band[0]), float(band[1])))
            if not isinstance(self.input, (str, Mapping)) or not self.input:
                raise ModelError('expected a load label such as "machine.Fz" or a table of '
                                 f"labels and amplitudes, got {self.input!r}", key="input")
        except ModelError as err:
            raise err.located(element=f'forcing "{self.name}"') from None

    @property
    def excitation(self) -> dict[str, complex]:
        """The load case, amplitudes included."""
        if isinstance(self.input, str):
            return {self.input: complex(self.amplitude)}
        return {label: complex(value) * self.amplitude for label, value in self.input.items()}
