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
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..engine import elements
from ..engine.plan import Plan, plan_for
from ..errors import AnalysisError, ModelError, did_you_mean
from ..model import coerce
from ..model.geometry import point_transfer
from ..model.labels import DOF_NAMES
from ..model.units import angular
from .excitation import LoadResponse, complex_array, element_response
from .response import frequency_grid, model_frequencies

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["BaseMotion", "base_motion_response", "acceleration_transmissibility",
           "BASE_INPUTS"]

#: Input labels of :func:`acceleration_transmissibility`: unit foundation accelerations.
BASE_INPUTS = tuple(f"ground.{name}" for name in DOF_NAMES)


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
    if TYPE_CHECKING:
        # What the constructor accepts; __post_init__ coerces to the stored types above.
        def __init__(self, acceleration: ArrayLike | None = None, about: ArrayLike = ...,
                     points: Mapping[str, ArrayLike] | None = None) -> None: ...

    def __post_init__(self) -> None:
        try:
            if (self.acceleration is None) == (self.points is None):
                raise ModelError("give exactly one of acceleration (uniform) or points "
                                 "(per ground attachment)", key="acceleration")
            object.__setattr__(self, "about", coerce.as_vector(self.about, "about"))
            if self.acceleration is not None:
                acc = complex_array(self.acceleration, "acceleration")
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
                    acc = complex_array(value, f"points.{name}")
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
        assert self.points is not None  # one of the two (__post_init__)
        names = [iso.name for iso in grounded]
        for name in self.points:
            if name not in names:
                raise AnalysisError(f'base motion: "{name}" is not a grounded isolator'
                                    f"{did_you_mean(name, names)}; grounded: {', '.join(names)}")
        return np.array([self.points.get(name, np.zeros(6)) for name in names])


def base_motion_response(system: System, frequencies_hz: ArrayLike,
                         motion: BaseMotion | Mapping[str, BaseMotion], *,
                         method: str = "auto", plan: Plan | None = None) -> LoadResponse:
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
    method : {"auto", "direct", "modal", "complex-modal", "condensed", "sparse"}
        The solver path (:mod:`vibiso.engine.solvers`).

    Returns
    -------
    LoadResponse
        Absolute motion of the bodies; ``motion(..., kind="acceleration")``
        per unit base acceleration is the acceleration transmissibility.
    """
    plan = plan_for(system, plan)
    named = {"base": motion} if isinstance(motion, BaseMotion) else dict(motion)
    if not named or not all(isinstance(m, BaseMotion) for m in named.values()):
        raise AnalysisError("expected a BaseMotion or a non-empty mapping of names to them")
    freq = frequency_grid(frequencies_hz, "frequencies_hz", positive=True)
    omega = angular(freq)
    grounded = [iso for iso in system.isolators if iso.grounded]
    # (nfreq, ngrounded, 6, ninputs) ground displacement at each point_b
    acc = np.stack([m.at_isolators(system) for m in named.values()], axis=-1)
    ground = -acc[None] / omega[:, None, None, None] ** 2
    d_ground = np.array([elements.ground_map(iso) for iso in grounded])[None] @ ground
    # the ground's pull on the bodies, -G^T Z_e(w) G_g u_g = G^T (force on body_a)
    pull = elements.isolator_forces(grounded, omega, d_ground)
    nf, ng, nin = len(freq), len(grounded), len(named)
    flat = pull.reshape(nf, 6 * ng, nin).transpose(1, 0, 2).reshape(6 * ng, nf * nin)
    deflection_map = elements.deflection_map(system, grounded)
    rhs = np.asarray(deflection_map.T @ flat).reshape(system.ndof, nf, nin).transpose(1, 0, 2)
    return element_response(system, freq, rhs, tuple(named), method, ground=d_ground,
                            plan=plan)


def acceleration_transmissibility(system: System, frequencies_hz: ArrayLike | None = None, *,
                                  about: ArrayLike = (0.0, 0.0, 0.0),
                                  method: str = "auto", plan: Plan | None = None) -> LoadResponse:
    """Response to a unit acceleration of the rigid foundation in each of its six directions.

    Inputs are :data:`BASE_INPUTS` (``"ground.x"`` ... ``"ground.rz"``,
    about the point ``about``); ``result.motion("machine.z", "ground.z",
    kind="acceleration")`` is the vertical acceleration transmissibility.  The grid
    defaults to :func:`~vibiso.analysis.response.model_frequencies`.
    """
    plan = plan_for(system, plan)
    if frequencies_hz is None:
        frequencies_hz = model_frequencies(system, plan=plan)
    about = coerce.as_vector(about, "about")
    motions = {label: BaseMotion(acceleration=np.eye(6)[n], about=about)
               for n, label in enumerate(BASE_INPUTS)}
    return base_motion_response(system, frequencies_hz, motions, method=method, plan=plan)
