"""Pure geometric functions: rotations, the skew matrix and rigid transfers.

Conventions (the paper's, eq. 9 and 17): a body's motion is the translation
``x`` of its centre of gravity and the small rotation ``alpha`` about axes
through it parallel to the global axes.  A point at lever arm ``r`` from the
CoG moves by ``x + alpha x r = x + R.T @ alpha`` with ``R = skew(r)``, and a
force ``f`` acting there gives the moment ``R @ f`` about the CoG.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ModelError

__all__ = [
    "skew",
    "rotation_matrix",
    "compose_rotations",
    "point_transfer",
    "block_rotation",
    "AXES",
]

AXES = {"x": 0, "y": 1, "z": 2}


def skew(r: ArrayLike) -> NDArray[np.float64]:
    """Cross-product matrix: ``skew(r) @ v == np.cross(r, v)``.

    Parameters
    ----------
    r : (3,) or (..., 3) array_like
        One vector, or a stack of them.

    Returns
    -------
    (3, 3) or (..., 3, 3) ndarray
        The paper's ``R_0i`` (eq. 9), one per vector.
    """
    arr = np.asarray(r, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ModelError(f"expected a 3-vector, got shape {arr.shape}", key="lever_arm")
    x, y, z = arr[..., 0], arr[..., 1], arr[..., 2]
    out = np.zeros((*arr.shape, 3))
    out[..., 0, 1], out[..., 0, 2] = -z, y
    out[..., 1, 0], out[..., 1, 2] = z, -x
    out[..., 2, 0], out[..., 2, 1] = -y, x
    return out


def rotation_matrix(axis: str, angle_deg: float) -> NDArray[np.float64]:
    """Active rotation about a global axis by ``angle_deg`` (right-hand rule).

    Parameters
    ----------
    axis : {"x", "y", "z"}
    angle_deg : float

    Returns
    -------
    (3, 3) ndarray
        Columns are the rotated images of the global unit vectors.

    Raises
    ------
    ModelError
        For an axis other than "x", "y", "z" (a ``ValueError`` too).
    """
    if axis not in AXES:
        raise ModelError(f'unknown axis {axis!r}; the axis is "x", "y" or "z"', key="axis")
    c, s = np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg))
    i = AXES[axis]
    j, k = (i + 1) % 3, (i + 2) % 3
    rot = np.eye(3)
    rot[j, j], rot[j, k], rot[k, j], rot[k, k] = c, -s, s, c
    return rot


def compose_rotations(rotations: list[tuple[str, float]]) -> NDArray[np.float64]:
    """Successive rotations about the fixed global axes, in the order listed.

    Parameters
    ----------
    rotations : list of (axis, angle_deg)

    Returns
    -------
    (3, 3) ndarray
        ``R_n @ ... @ R_2 @ R_1``: the first rotation is applied first.
    """
    total = np.eye(3)
    for axis, angle in rotations:
        total = rotation_matrix(axis, angle) @ total
    return total


def point_transfer(lever_arm: ArrayLike) -> NDArray[np.float64]:
    """The 6x6 map from a body's CoG motion to the motion of one of its points.

    Parameters
    ----------
    lever_arm : (3,) array_like
        The point's position relative to the body's CoG, global axes.

    Returns
    -------
    (6, 6) ndarray
        ``[[I, R.T], [0, I]]`` with ``R = skew(lever_arm)``.  Its transpose
        carries a force and moment at the point to the CoG.
    """
    t = np.eye(6)
    t[:3, 3:] = skew(lever_arm).T
    return t


def block_rotation(axes: ArrayLike) -> NDArray[np.float64]:
    """``blockdiag(A, A)``: rotates a 6-vector of translations and rotations.

    Parameters
    ----------
    axes : (3, 3) array_like
        Columns are the local axes in global coordinates (the paper's ``A_i``).

    Returns
    -------
    (6, 6) ndarray
    """
    a = np.asarray(axes, dtype=float)
    out = np.zeros((6, 6))
    out[:3, :3] = a
    out[3:, 3:] = a
    return out
