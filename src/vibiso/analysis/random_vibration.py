"""Random vibration: response PSDs and RMS values for one stationary random input.

The input is a one-sided PSD per Hz on a frequency grid: of a force load
(N^2/Hz) or of a base acceleration ((m/s^2)^2/Hz).  Each response PSD is
``|H|^2 S`` with ``H`` the harmonic response to the input's amplitudes, and
each RMS the square root of its trapezoidal integral over the grid.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.integrate
from numpy.typing import ArrayLike, NDArray

from ..engine.plan import Plan, plan_for
from ..errors import AnalysisError
from ..model.labels import pick
from ..model.units import angular
from .base_motion import BaseMotion, base_motion_response
from .excitation import LoadResponse, PointLoad, load_columns, load_response
from .response import frequency_grid

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["RandomResponse", "random_response"]


@dataclass(frozen=True, eq=False)
class RandomResponse:
    """Response PSDs (one-sided, per Hz) to one random input, and their RMS values.

    A thin view of the harmonic response to the input's amplitudes,
    :attr:`response` (a :class:`~vibiso.analysis.excitation.LoadResponse`):
    every PSD is ``|H|^2 S`` of its outputs, computed when asked for.  The
    labels (``frequencies_hz``, ``outputs``, ``inputs``, ``dof_labels``,
    ``isolators``, ``grounded``) and ``method`` are the response's.

    Attributes
    ----------
    response : LoadResponse
        The harmonic response ``H`` to the input, one input column.
    input_psd : (nfreq,) ndarray
        N^2/Hz for a force input, (m/s^2)^2/Hz for base acceleration.
    values : (nfreq, noutputs, 1) ndarray
        ``|H|^2 S`` of every output of :attr:`response`.
    displacement_psd, acceleration_psd : (nfreq, ndof) ndarray
        Absolute motion, m^2/Hz (rad^2/Hz) and (m/s^2)^2/Hz.
    deflection_psd, force_psd : (nfreq, nisolators, 6) ndarray
        Local axes; the force is the isolator's force on its body_a.
    transmitted_psd : (nfreq, ngrounded, 6) ndarray
        Global axes, at each grounded isolator's force point (``point_b``, or a
        bushing's elastic centre): the force on the foundation.
    rms : (noutputs,) ndarray
        The RMS of every output of :attr:`response`: the square root of the
        trapezoidal integral of its PSD over the grid.
    method : str
        The solver path of the harmonic responses (:mod:`vibiso.engine.solvers`).
    """

    response: LoadResponse
    input_psd: NDArray[np.float64]

    @property
    def frequencies_hz(self) -> NDArray[np.float64]:
        return self.response.frequencies_hz

    @property
    def outputs(self) -> tuple[str, ...]:
        return self.response.outputs

    @property
    def inputs(self) -> tuple[str, ...]:
        return self.response.inputs

    @property
    def method(self) -> str:
        return self.response.method

    @property
    def dof_labels(self) -> tuple[str, ...]:
        return self.response.dof_labels

    @property
    def isolators(self) -> tuple[str, ...]:
        return self.response.isolators

    @property
    def grounded(self) -> tuple[str, ...]:
        return self.response.grounded

    @property
    def values(self) -> NDArray[np.float64]:
        return _power(self.response.values, self.input_psd)[..., None]

    @property
    def displacement_psd(self) -> NDArray[np.float64]:
        return _power(self.response.displacements, self.input_psd)

    @property
    def acceleration_psd(self) -> NDArray[np.float64]:
        return self.displacement_psd * angular(self.frequencies_hz)[:, None] ** 4

    @property
    def deflection_psd(self) -> NDArray[np.float64]:
        return _power(self.response.deflections, self.input_psd)

    @property
    def force_psd(self) -> NDArray[np.float64]:
        return _power(self.response.forces, self.input_psd)

    @property
    def transmitted_psd(self) -> NDArray[np.float64]:
        return _power(self.response.transmitted, self.input_psd)

    def _integrate(self, psd: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.sqrt(scipy.integrate.trapezoid(psd, self.frequencies_hz, axis=0))

    @property
    def rms(self) -> NDArray[np.float64]:
        """``(noutputs,)`` RMS of every output of :attr:`response` over the grid."""
        return self._integrate(self.values[..., 0])

    def motion_rms(self, output: str, kind: str = "displacement") -> float:
        """RMS displacement or acceleration of one DOF over the grid."""
        if kind not in ("displacement", "acceleration"):
            raise AnalysisError(f'unknown kind "{kind}"; use "displacement" or "acceleration"')
        psd = self.displacement_psd if kind == "displacement" else self.acceleration_psd
        return float(self._integrate(psd[:, pick(self.dof_labels, output, "output")]))

    def deflection_rms(self, isolator: str) -> NDArray[np.float64]:
        """``(6,)`` RMS local deflection of one isolator."""
        return self._integrate(self.deflection_psd[:, pick(self.isolators, isolator,
                                                            "isolator")])

    def force_rms(self, isolator: str) -> NDArray[np.float64]:
        """``(6,)`` RMS local force and moment of one isolator."""
        return self._integrate(self.force_psd[:, pick(self.isolators, isolator, "isolator")])

    def transmitted_rms(self) -> NDArray[np.float64]:
        """``(ngrounded, 6)`` RMS force and moment on the foundation, global axes."""
        return self._integrate(self.transmitted_psd)


def random_response(system: System, frequencies_hz: ArrayLike, psd: ArrayLike,
                    excitation: BaseMotion | PointLoad | Sequence[PointLoad] | ArrayLike, *,
                    method: str = "auto", plan: Plan | None = None) -> RandomResponse:
    """Response PSDs and RMS values ``|H|^2 S`` for one random input.

    Parameters
    ----------
    system : System
    frequencies_hz : (nfreq,) array_like
        Strictly increasing, at least two, > 0 Hz for base motion; fine
        enough to resolve every resonance's half-power band (``f_n / Q``),
        since the RMS is the trapezoidal integral over this grid.
    psd : float or (nfreq,) array_like
        One-sided, per Hz, >= 0; a float is white noise.  Scales the
        squared amplitudes of ``excitation``.
    excitation : BaseMotion, PointLoad, sequence of PointLoad, or (ndof,) array_like
        Base acceleration ((m/s^2)^2/Hz) or a force load (N^2/Hz).
    method : {"auto", "direct", "modal", "complex-modal", "condensed", "sparse"}
        The solver path (:mod:`vibiso.engine.solvers`); the result records it.

    Returns
    -------
    RandomResponse
    """
    plan = plan_for(system, plan)
    freq = frequency_grid(frequencies_hz, "frequencies_hz",
                          positive=isinstance(excitation, BaseMotion))
    if freq.size < 2 or np.any(np.diff(freq) <= 0):
        raise AnalysisError("a random analysis needs at least two strictly increasing "
                            "frequencies (the RMS integrates over them)")
    try:
        spectrum = np.asarray(psd, dtype=float)
    except (TypeError, ValueError):
        raise AnalysisError(f"the PSD must be numbers, got {psd!r}") from None
    if spectrum.ndim == 0:
        spectrum = np.full(freq.shape, float(spectrum))
    if spectrum.shape != freq.shape:
        raise AnalysisError(f"the PSD must be one number or one per frequency ({freq.size}), "
                            f"got shape {spectrum.shape}")
    if not np.all(np.isfinite(spectrum)) or np.any(spectrum < 0):
        raise AnalysisError("the PSD must be finite and >= 0")
    if isinstance(excitation, BaseMotion):
        h = base_motion_response(system, freq, excitation, method=method, plan=plan)
    else:
        columns = load_columns(system, excitation)
        if columns.shape[1] != 1:
            raise AnalysisError("a random analysis takes one input: give one load column")
        h = load_response(system, freq, columns, method=method, plan=plan)
    return RandomResponse(response=h, input_psd=spectrum)


def _power(values: NDArray[np.complex128], spectrum: NDArray[np.float64]) -> NDArray[np.float64]:
    """``|H|^2 S`` of a single-input response, frequency first."""
    return np.abs(values[..., 0]) ** 2 * spectrum.reshape((-1,) + (1,) * (values.ndim - 2))
