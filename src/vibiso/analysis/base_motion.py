"""Base motion: a prescribed harmonic motion of the foundation, uniform or per
ground attachment point, and the acceleration transmissibility.

A grounded isolator's deflection is its body side's motion minus the ground's
motion ``u_g`` at ``point_b``, so the ground loads the bodies by
``-G^T Z_e(w) G_g u_g``: ``Z_e`` is the complex element stiffness with
``i w C``, and ``G`` and ``G_g`` map the body's and the ground's motion to the
local deflection (for the paper's element ``G_g = -B^T``, the rotation to
local axes).  The response is the bodies' absolute motion.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..model import coerce
from ..engine.assembly import element_dynamic_stiffness, element_map
from ..errors import AnalysisError, ModelError, did_you_mean
from .excitation import LoadResponse, _complex_array, _element_results
from .response import frequency_grid
from ..engine.solvers import CHUNK_ENTRIES
from ..model.geometry import point_transfer
from ..model.system import DOF_NAMES, RigidBody, System

if TYPE_CHECKING:
    from ..model.system import Isolator

__all__ = ["BaseMotion", "base_motion_response", "acceleration_transmissibility",
           "BASE_INPUTS"]

#: Input labels of :func:`acceleration_transmissibility`: unit foundation accelerations.
BASE_INPUTS = tuple(f"ground.{name}" for name in DOF_NAMES)
#: Complex entries per frequency chunk of dynamic stiffness (bounds memory).


@dataclass(frozen=True, eq=False)
class BaseMotion:
    """A prescribed harmonic acceleration of the foundation.

    Give exactly one of:

    acceleration : (6,) array_like of complex
        The rigid foundation's acceleration ``[ax, ay, az, alpha_x, alpha_y, alpha_z]``
        (m/s^2, rad/s^2) about the point ``about``.
    points : mapping of str to (3,) or (6,) array_like of complex
        Per grounded isolator (by name), the ground's acceleration at its
        ``point_b``: translations, or translations and rotations.  Grounded
        isolators not named stand still.

    The amplitudes are the same at every frequency: per unit of them the
    response is a transmissibility.
    """

    acceleration: NDArray[np.complex128] | None = None
    about: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    points: Mapping[str, NDArray[np.complex128]] | None = None

    def __post_init__(self) -> None:
        try:
            if (self.acceleration is None) == (self.points is None):
                raise ModelError("give exactly one of acceleration (uniform) or points "
                                 "(per ground attachment)", key="acceleration")
            object.__setattr__(self, "about", coerce.as_vector(self.about, "about"))
            if self.acceleration is not None:
                acc = _complex_array(self.acceleration, "acceleration")
                if acc.shape != (6,):
                    raise ModelError(f"expected 6 values [ax, ay, az, alpha_x, alpha_y, alpha_z], "
                                     f"got shape {acc.shape}", key="acceleration")
                object.__setattr__(self, "acceleration", acc)
            else:
                if not isinstance(self.points, Mapping) or not self.points:
                    raise ModelError("expected a non-empty table of isolator name to "
                                     "acceleration", key="points")
                points = {}
                for name, value in self.points.items():
                    acc = _complex_array(value, f"points.{name}")
                    if acc.shape not in ((3,), (6,)):
                        raise ModelError(f"expected 3 or 6 values, got shape {acc.shape}",
                                         key=f"points.{name}")
                    points[name] = np.concatenate([acc, np.zeros(6 - acc.size)])
                object.__setattr__(self, "points", points)
        except ModelError as err:
            raise err.located(element="base motion") from None

    def at_isolators(self, system: System) -> NDArray[np.complex128]:
        """``(ngrounded, 6)`` the ground's acceleration at each grounded isolator's point_b."""
        grounded = [iso for iso in system.isolators if iso.grounded]
        if not grounded:
            raise AnalysisError('the model has no isolator to the ground (body_b = "ground")')
        if self.acceleration is not None:
            return np.array([point_transfer(iso.point_b - self.about) @ self.acceleration
                             for iso in grounded])
        names = [iso.name for iso in grounded]
        for name in self.points:
            if name not in names:
                raise AnalysisError(f'base motion: "{name}" is not a grounded isolator'
                                    f"{did_you_mean(name, names)}; grounded: {', '.join(names)}")
        return np.array([self.points.get(name, np.zeros(6)) for name in names])


def _dynamic_solve(system: System, freq: NDArray[np.float64],
                   rhs: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """``(nfreq, ndof, nloads)`` response to loads that change with frequency.

    :func:`vibiso.analysis.response.solve_displacements` takes one load matrix for the
    whole grid; base motion's load depends on ``w``, so this solves
    ``Z(w) q = rhs(w)`` with the same chunked dynamic stiffness.
    """
    omega = 2 * np.pi * freq
    out = np.empty(rhs.shape, dtype=complex)
    chunk = max(1, CHUNK_ENTRIES // system.ndof**2)
    for start in range(0, len(omega), chunk):
        part = slice(start, start + chunk)
        out[part] = np.linalg.solve(system.matrices.dynamic_stiffness(omega[part]), rhs[part])
    return out


def _ground_map(system: System, iso: Isolator) -> NDArray[np.float64]:
    """``(6, 6)``: local deflection per ground motion (translations, rotations) at ``point_b``.

    Found by standing a phantom body with its CoG at ``point_b`` in for the
    ground, so it follows whatever formulation :func:`element_map` uses.
    """
    body = system.body(iso.body_a)
    name = "ground motion" if body.name != "ground motion" else "ground motion 2"
    phantom = RigidBody(name, 1.0, [1.0, 1.0, 1.0], cog=iso.point_b)
    aux = System((body, phantom), (replace(iso, body_b=name),))
    emap = element_map(aux, aux.isolators[0])
    columns = [list(emap.dofs).index(6 + j) for j in range(6)]
    return emap.local[:, columns]


def base_motion_response(system: System, frequencies_hz: ArrayLike,
                         motion: BaseMotion | Mapping[str, BaseMotion]) -> LoadResponse:
    """Response of the bodies to a prescribed harmonic foundation acceleration.

    Each grounded isolator's deflection is its body side's motion minus the
    ground's at ``point_b``; the ground displacement is ``-a / w^2``.

    Parameters
    ----------
    system : System
    frequencies_hz : (nfreq,) array_like
        > 0 Hz.
    motion : BaseMotion or mapping of str to BaseMotion
        One input (``"base"``), or several named ones.

    Returns
    -------
    LoadResponse
        Absolute motion of the bodies; ``motion(..., kind="acceleration")``
        per unit base acceleration is the acceleration transmissibility.
    """
    named = {"base": motion} if isinstance(motion, BaseMotion) else dict(motion)
    if not named or not all(isinstance(m, BaseMotion) for m in named.values()):
        raise AnalysisError("expected a BaseMotion or a non-empty mapping of names to them")
    freq = frequency_grid(frequencies_hz, "frequencies_hz", positive=True)
    omega = 2 * np.pi * freq
    # (nfreq, ngrounded, 6, ninputs) ground displacement at each point_b
    acc = np.stack([m.at_isolators(system) for m in named.values()], axis=-1)
    ground = -acc[None] / omega[:, None, None, None] ** 2
    rhs = np.zeros((len(freq), system.ndof, len(named)), dtype=complex)
    ground_deflection = np.empty_like(ground)
    for n, iso in enumerate(iso for iso in system.isolators if iso.grounded):
        emap = element_map(system, iso)
        z = element_dynamic_stiffness(iso, omega)
        d_ground = np.einsum("ab,fbn->fan", _ground_map(system, iso), ground[:, n])
        ground_deflection[:, n] = d_ground
        rhs[:, emap.dofs] -= np.einsum("ba,fbc,fcn->fan", emap.local, z, d_ground)
    q = _dynamic_solve(system, freq, rhs)
    return _element_results(system, freq, q, tuple(named), ground_deflection)


def acceleration_transmissibility(system: System, frequencies_hz: ArrayLike,
                                  about: ArrayLike = (0.0, 0.0, 0.0)) -> LoadResponse:
    """Response to a unit acceleration of the rigid foundation in each of its six directions.

    Inputs are :data:`BASE_INPUTS` (``"ground.x"`` ... ``"ground.rz"``,
    about the point ``about``); ``result.motion("machine.z", "ground.z",
    kind="acceleration")`` is the vertical acceleration transmissibility.
    """
    about = coerce.as_vector(about, "about")
    motions = {label: BaseMotion(acceleration=np.eye(6)[n], about=about)
               for n, label in enumerate(BASE_INPUTS)}
    return base_motion_response(system, frequencies_hz, motions)
