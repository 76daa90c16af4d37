"""Unit conversions and constants every layer shares.

Frequencies are stored in Hz and angular frequencies derived here, once:
no other module writes ``2 * pi``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["STANDARD_GRAVITY", "angular", "hertz"]

#: Standard acceleration of gravity, m/s^2 (ISO 80000-3): the default gravity everywhere.
STANDARD_GRAVITY = 9.80665


def angular(frequencies_hz: ArrayLike) -> NDArray[np.float64]:
    """Angular frequencies (rad/s) of frequencies in Hz."""
    return 2 * np.pi * np.asarray(frequencies_hz, dtype=float)


def hertz(omega: ArrayLike) -> NDArray[np.float64]:
    """Frequencies in Hz of angular frequencies (rad/s)."""
    return np.asarray(omega, dtype=float) / (2 * np.pi)
