"""Unit conversions and constants every layer shares.

Frequencies are stored in Hz and angular frequencies derived here, once:
no other module writes ``2 * pi``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["GRAVITY", "angular", "hertz"]

#: The one default acceleration of gravity, m/s^2, of System, the model file and
#: solve_static: 9.81, the value engineers and mount catalogues quote (standard gravity,
#: 9.80665, differs by 0.03 %; give ``gravity`` explicitly to use it).
GRAVITY = 9.81


def angular(frequencies_hz: ArrayLike) -> NDArray[np.float64]:
    """Angular frequencies (rad/s) of frequencies in Hz."""
    return 2 * np.pi * np.asarray(frequencies_hz, dtype=float)


def hertz(omega: ArrayLike) -> NDArray[np.float64]:
    """Frequencies in Hz of angular frequencies (rad/s)."""
    return np.asarray(omega, dtype=float) / (2 * np.pi)
