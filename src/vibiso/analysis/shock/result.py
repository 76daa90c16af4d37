"""The result of a transient shock analysis: time histories, their peaks, the limits exceeded."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ...errors import AnalysisError, did_you_mean
from ...model.labels import DOF_NAMES
from ...model.units import GRAVITY

__all__ = ["ShockResponse", "Peak", "Exceedance", "AXES_LOCAL", "AXES_GLOBAL"]

#: Labels of an isolator's local deflection and force components.
AXES_LOCAL = ("p", "q", "r", "rp", "rq", "rr")
#: Labels of a point's displacement components (global axes).
AXES_GLOBAL = ("x", "y", "z")


@dataclass(frozen=True)
class Peak:
    """The largest absolute value of one time history, and when it happens.

    Attributes
    ----------
    quantity : str
        ``"absolute acceleration"``, ``"relative displacement"``,
        ``"isolator deflection"``, ``"isolator force"`` or ``"point displacement"``.
    label : str
        ``"machine.z"``, ``"I1.p"``, ``"pipe flange.|xyz|"`` (a magnitude).
    value : float
        SI (m, N, m/s^2, rad, rad/s^2); signed, as it is at ``time_s``.
    time_s : float
    """

    quantity: str
    label: str
    value: float
    time_s: float


@dataclass(frozen=True)
class Exceedance:
    """A shock limit exceeded: an isolator's ``max_shock_deflection`` or a point's ``sway_space``.

    Attributes
    ----------
    kind : {"isolator", "point"}
    name : str
        The isolator or point.
    component : str
        ``"|pqr|"`` or ``"|xyz|"`` for a limit on the magnitude of the
        translation, else the axis (``"p"``, ``"x"``, ...).
    peak : float
        m, the largest absolute value reached.
    limit : float
        m, the clearance.
    time_s : float
        When the peak is reached.
    """

    kind: str
    name: str
    component: str
    peak: float
    limit: float
    time_s: float

    @property
    def ratio(self) -> float:
        """``peak / limit`` (> 1)."""
        return self.peak / self.limit


def _peak(history: NDArray[np.float64], times: NDArray[np.float64]) -> tuple[float, float]:
    n = int(np.argmax(np.abs(history)))
    return float(history[n]), float(times[n])


@dataclass(frozen=True, eq=False)
class ShockResponse:
    """The response of a model to a shock of its foundation, in time.

    The foundation moves rigidly: its acceleration is ``excitation(t)``
    times ``direction`` (a 6-vector about the point ``about``).  Motion
    relative to the foundation is the bodies' motion minus the foundation's
    rigid motion carried to each body's CoG.

    Attributes
    ----------
    name : str
        The shock case.
    times_s : (ntimes,) ndarray
    excitation : (ntimes,) ndarray
        The foundation's acceleration, m/s^2 (the pulse or record on the grid).
    direction : (6,) ndarray
        The foundation's acceleration per unit ``excitation``.
    about : (3,) ndarray
    dof_labels : tuple of str
    relative_displacement, relative_velocity : (ntimes, ndof) ndarray
        Of each body's CoG, relative to the foundation.
    absolute_acceleration : (ntimes, ndof) ndarray
        m/s^2 and rad/s^2.
    foundation_displacement : (ntimes, ndof) ndarray
        The foundation's rigid motion at each body's CoG.
    isolators : tuple of str
    deflections, forces : (ntimes, nisolators, 6) ndarray
        Local (p, q, r, then rotations); forces on body_a (docs/develop.md).
    points : tuple of str
    point_displacement : (ntimes, npoints, 3) ndarray
        Of each named point relative to the foundation, global axes, m.
    shock_limits : tuple of (str, str, float or (3,) ndarray)
        ``(kind, name, limit)`` of each isolator's ``max_shock_deflection``
        and each point's ``sway_space``.
    method : str
        ``"modal"`` (exact modal recurrence) or ``"direct"`` (exact
        state-space recurrence); with a truncated basis, how many modes.
    damping : str
        How the model's damping was taken into the time domain.
    """

    name: str
    times_s: NDArray[np.float64]
    excitation: NDArray[np.float64]
    direction: NDArray[np.float64]
    about: NDArray[np.float64]
    dof_labels: tuple[str, ...]
    relative_displacement: NDArray[np.float64]
    relative_velocity: NDArray[np.float64]
    absolute_acceleration: NDArray[np.float64]
    foundation_displacement: NDArray[np.float64]
    isolators: tuple[str, ...]
    deflections: NDArray[np.float64]
    forces: NDArray[np.float64]
    points: tuple[str, ...]
    point_displacement: NDArray[np.float64]
    shock_limits: tuple[tuple[str, str, object], ...]
    method: str
    damping: str

    @property
    def absolute_displacement(self) -> NDArray[np.float64]:
        """``(ntimes, ndof)`` the bodies' motion: relative plus the foundation's."""
        return self.relative_displacement + self.foundation_displacement

    @property
    def acceleration_g(self) -> NDArray[np.float64]:
        """``(ntimes, ndof)`` absolute acceleration in g (rotations in rad/s^2 / g)."""
        return self.absolute_acceleration / GRAVITY

    def _dof(self, output: str) -> int:
        if output not in self.dof_labels:
            raise AnalysisError(f"unknown output {output!r}{did_you_mean(output, self.dof_labels)}"
                                f"; outputs are <body>.<{'|'.join(DOF_NAMES)}>")
        return self.dof_labels.index(output)

    def motion(self, output: str, *, kind: str = "relative") -> NDArray[np.float64]:
        """``(ntimes,)`` one DOF's history: ``kind`` is ``"relative"`` (displacement to the
        foundation), ``"absolute"`` (displacement), ``"velocity"`` (relative) or
        ``"acceleration"`` (absolute)."""
        arrays = {"relative": self.relative_displacement, "absolute": None,
                  "velocity": self.relative_velocity, "acceleration": self.absolute_acceleration}
        if kind not in arrays:
            raise AnalysisError(f"unknown kind {kind!r}{did_you_mean(kind, arrays)}; kinds are "
                                f"{', '.join(arrays)}")
        k = self._dof(output)
        if kind == "absolute":
            return self.absolute_displacement[:, k]
        history = arrays[kind]
        assert history is not None  # only "absolute" is None, computed above
        return history[:, k]

    def point(self, name: str) -> NDArray[np.float64]:
        """``(ntimes, 3)`` the named point's displacement relative to the foundation."""
        if name not in self.points:
            known = ", ".join(self.points) or "none (add [[points]] to the model)"
            raise AnalysisError(f"unknown point {name!r}{did_you_mean(name, self.points)}; the "
                                f"points are {known}")
        return self.point_displacement[:, self.points.index(name)]

    def isolator(self, name: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(deflection, force)`` of one isolator, each ``(ntimes, 6)`` local."""
        if name not in self.isolators:
            raise AnalysisError(f"unknown isolator {name!r}{did_you_mean(name, self.isolators)}")
        n = self.isolators.index(name)
        return self.deflections[:, n], self.forces[:, n]

    @property
    def peaks(self) -> tuple[Peak, ...]:
        """The peak of every time history: body DOFs, isolators (local axes), points."""
        t = self.times_s
        out = []
        for quantity, array in (("absolute acceleration", self.absolute_acceleration),
                                ("relative displacement", self.relative_displacement)):
            out += [Peak(quantity, label, *_peak(array[:, k], t))
                    for k, label in enumerate(self.dof_labels)]
        for quantity, array in (("isolator deflection", self.deflections),
                                ("isolator force", self.forces)):
            out += [Peak(quantity, f"{name}.{axis}", *_peak(array[:, n, a], t))
                    for n, name in enumerate(self.isolators) for a, axis in enumerate(AXES_LOCAL)]
        for n, name in enumerate(self.points):
            out += [Peak("point displacement", f"{name}.{axis}",
                         *_peak(self.point_displacement[:, n, a], t))
                    for a, axis in enumerate(AXES_GLOBAL)]
            out.append(Peak("point displacement", f"{name}.|xyz|",
                            *_peak(np.linalg.norm(self.point_displacement[:, n], axis=1), t)))
        return tuple(out)

    def peak(self, quantity: str, label: str) -> Peak:
        """The :class:`Peak` of one history, by quantity and label."""
        for p in self.peaks:
            if p.quantity == quantity and p.label == label:
                return p
        labels = [p.label for p in self.peaks if p.quantity == quantity]
        if not labels:
            kinds = sorted({p.quantity for p in self.peaks})
            raise AnalysisError(f"unknown quantity {quantity!r}{did_you_mean(quantity, kinds)}; "
                                f"quantities are {', '.join(kinds)}")
        raise AnalysisError(f"no {quantity} {label!r}{did_you_mean(label, labels)}")

    @property
    def exceedances(self) -> tuple[Exceedance, ...]:
        """Every ``max_shock_deflection`` and ``sway_space`` exceeded, in model order."""
        out = []
        for kind, name, limit in self.shock_limits:
            if kind == "isolator":
                motion = self.deflections[:, self.isolators.index(name), :3]
                axes, total = ("p", "q", "r"), "|pqr|"
            else:
                motion = self.point_displacement[:, self.points.index(name)]
                axes, total = AXES_GLOBAL, "|xyz|"
            limits = np.asarray(limit, dtype=float)
            if limits.ndim == 0:
                histories, labels, limits = ([np.linalg.norm(motion, axis=1)], [total],
                                             np.atleast_1d(limits))
            else:
                histories, labels = list(np.abs(motion).T), list(axes)
            for history, label, lim in zip(histories, labels, limits):
                value, when = _peak(history, self.times_s)
                if abs(value) > lim:
                    out.append(Exceedance(kind, name, label, abs(value), float(lim), when))
        return tuple(out)
