"""Forced response: FRFs and the forces transmitted to the foundation.

Every response is ``Z(w) q = F`` solved by the one dispatch,
:func:`vibiso.engine.solvers.solve` (the paper's eq. 68 without forming the
inverse), for the loads asked for and observed only where asked; isolator
forces come from the element layer, :mod:`vibiso.engine.elements`.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..engine import elements, solvers
from ..engine.plan import Plan, plan_for
from ..engine.solvers import check_static
from ..errors import AnalysisError, FrequencyTableWarning, did_you_mean
from ..model.geometry import block_rotation
from ..model.labels import LOAD_NAMES
from ..model.units import angular
from .harmonic import HarmonicResponse, label_index

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["FrequencyResponse", "TransmittedForces", "frf", "transmitted_forces",
           "load_vector", "load_resultant", "default_frequencies", "frequency_grid",
           "check_static", "TransmittedSummary", "transmitted_summary", "KINDS",
           "grounded_forces"]

#: Power of ``i w`` that turns a receptance into each kind of FRF.
KINDS = {"receptance": 0, "mobility": 1, "accelerance": 2}


@dataclass(frozen=True, eq=False)
class FrequencyResponse(HarmonicResponse):
    """FRFs between unit loads and DOFs: a :class:`~vibiso.analysis.harmonic.HarmonicResponse`.

    Attributes
    ----------
    frequencies_hz : (nfreq,) ndarray
    values : (nfreq, noutputs, ninputs) complex ndarray
        m/N (or rad/N, m/(N m), rad/(N m)) for receptance; times ``i w`` for
        mobility, ``-w^2`` for accelerance.
    outputs, inputs : tuple of str
        DOF labels and load labels, in the order of ``values``' axes.
    kind : {"receptance", "mobility", "accelerance"}
    method : str
        The solver path that computed it (:mod:`vibiso.engine.solvers`).
    """

    kind: str = "receptance"

    def _repr_html_(self) -> str:
        """A summary as HTML, for Jupyter."""
        from ..notebook import frf_html
        return frf_html(self)


@dataclass(frozen=True, eq=False)
class TransmittedForces:
    """Forces and moments that grounded isolators apply to the foundation.

    The isolator-by-component view of a
    :class:`~vibiso.analysis.harmonic.HarmonicResponse` (:attr:`response`,
    outputs ``"<isolator>.Fx"`` ... ``"<isolator>.Mz"``, one input: the
    load case).  The force is the opposite of the isolator's force on its
    body_a (the sign convention of :mod:`vibiso.engine.elements`).

    Attributes
    ----------
    frequencies_hz : (nfreq,) ndarray
    values : (nfreq, nisolators, 6) complex ndarray
        Fx, Fy, Fz (N) and Mx, My, Mz (N m) at each isolator's ground
        attachment point, global axes, per unit of the excitation.
    isolators : tuple of str
    points : (nisolators, 3) ndarray
        The ground attachment points.
    excitation : dict of str to complex
        The load case: load label to complex amplitude.
    method : str
        The solver path that computed it (:mod:`vibiso.engine.solvers`).
    """

    frequencies_hz: NDArray[np.float64]
    values: NDArray[np.complex128]
    isolators: tuple[str, ...]
    points: NDArray[np.float64]
    excitation: dict[str, complex]
    method: str

    @property
    def inputs(self) -> tuple[str, ...]:
        """The one input's label: the load label, or ``"load case"`` for a combination."""
        return tuple(self.excitation) if len(self.excitation) == 1 else ("load case",)

    @property
    def response(self) -> HarmonicResponse:
        """The same numbers as a :class:`~vibiso.analysis.harmonic.HarmonicResponse`."""
        return HarmonicResponse(
            frequencies_hz=self.frequencies_hz,
            values=self.values.reshape(len(self.frequencies_hz), -1, 1),
            outputs=tuple(f"{name}.{c}" for name in self.isolators for c in LOAD_NAMES),
            inputs=self.inputs, method=self.method)

    components = LOAD_NAMES

    def component(self, name: str) -> NDArray[np.complex128]:
        """``(nfreq, nisolators)`` one component, e.g. ``"Fz"``."""
        return self.values[:, :, _index(self.components, name, "component")]

    def summed_magnitude(self, name: str = "Fz") -> NDArray[np.float64]:
        """``(nfreq,)`` sum over isolators of ``|component|``: the paper's Figures 9 and 10."""
        return np.abs(self.component(name)).sum(axis=1)

    def resultant(self, about: ArrayLike = (0.0, 0.0, 0.0)) -> NDArray[np.complex128]:
        """``(nfreq, 6)`` total force and moment on the foundation about the point ``about``."""
        arms = self.points - np.asarray(about, dtype=float)
        forces, moments = self.values[..., :3], self.values[..., 3:]
        total_moment = (moments + np.cross(arms[None], forces)).sum(axis=1)
        return np.concatenate([forces.sum(axis=1), total_moment], axis=1)

    def _repr_html_(self) -> str:
        """A summary as HTML, for Jupyter."""
        from ..notebook import transmitted_html
        return transmitted_html(self)


_index = label_index


def load_vector(system: System, label: str) -> NDArray[np.float64]:
    """``(ndof,)`` generalised load of a unit load ``"<body>.Fx|Fy|Fz|Mx|My|Mz"`` at a CoG."""
    body, _, load = label.rpartition(".")
    if body not in system.body_index or load not in LOAD_NAMES:
        known = [f"{b.name}.{name}" for b in system.bodies for name in LOAD_NAMES]
        raise AnalysisError(
            f'unknown input "{label}"{did_you_mean(label, known)}: an input is '
            f"<body>.Fx|Fy|Fz|Mx|My|Mz with a body of {', '.join(system.body_index)}")
    out = np.zeros(system.ndof)
    out[6 * system.body_index[body] + LOAD_NAMES.index(load)] = 1.0
    return out


def load_resultant(system: System, load: ArrayLike,
                   about: ArrayLike = (0.0, 0.0, 0.0)) -> NDArray[np.complex128]:
    """``(6,)`` total force and moment about ``about`` of a generalised load at the CoGs."""
    load = np.asarray(load)
    out = np.zeros(6, dtype=np.result_type(load, float))
    for n, body in enumerate(system.bodies):
        force, moment = load[6 * n:6 * n + 3], load[6 * n + 3:6 * n + 6]
        out[:3] += force
        out[3:] += moment + np.cross(body.cog - np.asarray(about, dtype=float), force)
    return out


def default_frequencies(natural_hz: ArrayLike, forcing_hz: Sequence[float] = (),
                        points_per_decade: int = 200) -> NDArray[np.float64]:
    """A log grid from a decade below the lowest mode to three times the highest.

    Whole decades of ``points_per_decade`` points, widened to hold every
    forcing frequency; 0.1 to 100 Hz for a model with no non-zero mode.

    Parameters
    ----------
    natural_hz : (nmodes,) array_like
        The natural frequencies.
    forcing_hz : sequence of float
    points_per_decade : int
    """
    natural = np.asarray(natural_hz, dtype=float)
    positive = natural[natural > 0]
    low = positive.min() / 10 if positive.size else 0.1
    high = positive.max() * 3 if positive.size else 100.0
    if len(forcing_hz):
        low, high = min(low, min(forcing_hz) / 2), max(high, max(forcing_hz) * 2)
    start, stop = np.floor(np.log10(low)), np.ceil(np.log10(high))
    return np.logspace(start, stop, round((stop - start) * points_per_decade) + 1)


def frequency_grid(values: ArrayLike, key: str = "frequencies_hz", *,
                   positive: bool = False) -> NDArray[np.float64]:
    """A checked 1-D grid of frequencies (or speeds): finite, >= 0 (> 0 if ``positive``)."""
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise AnalysisError(f"{key} must be a non-empty 1-D array, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0) or (positive and np.any(arr == 0)):
        raise AnalysisError(f"{key} must be finite and {'> 0' if positive else '>= 0'}")
    return arr


def frf(system: System, frequencies_hz: ArrayLike, inputs: Sequence[str],
        outputs: Sequence[str], *, kind: str = "receptance",
        method: str = "auto", plan: Plan | None = None) -> FrequencyResponse:
    """Frequency response functions between unit loads at CoGs and DOFs.

    Parameters
    ----------
    system : System
    frequencies_hz : (nfreq,) array_like
        Hz, >= 0 (0 Hz gives the static flexibility; an error for a model
        with rigid-body modes).
    inputs : sequence of str
        Unit loads ``"<body>.Fx"`` ... ``"<body>.Mz"`` at the body's CoG.
    outputs : sequence of str
        DOF labels, e.g. ``"machine.z"``, ``"I1.mass.rx"``.
    kind : {"receptance", "mobility", "accelerance"}
    method : {"auto", "direct", "modal", "complex-modal", "condensed", "sparse"}
        The solver path; ``"auto"`` picks the fastest exact one
        (:func:`vibiso.engine.solvers.choose_method`).

    Returns
    -------
    FrequencyResponse
    """
    plan = plan_for(system, plan)
    if kind not in KINDS:
        raise AnalysisError(f'unknown kind "{kind}"{did_you_mean(kind, KINDS)}; '
                            f"use one of {', '.join(KINDS)}")
    _check_method(method)
    inputs, outputs = _labels(inputs, "inputs"), _labels(outputs, "outputs")
    rows = [_index(system.dof_labels, label, "output") for label in outputs]
    loads = np.column_stack([load_vector(system, label) for label in inputs])
    freq = frequency_grid(frequencies_hz)
    observe = np.zeros((len(rows), system.ndof))
    observe[np.arange(len(rows)), rows] = 1.0
    response, used = solvers.solve(system, freq, loads, observe, method, plan=plan)
    response *= ((1j * angular(freq)) ** KINDS[kind])[:, None, None]
    return FrequencyResponse(frequencies_hz=freq, values=response, outputs=outputs,
                             inputs=inputs, kind=kind, method=used)


def _check_method(method: str) -> None:
    if method not in solvers.METHODS:
        raise AnalysisError(f'unknown method "{method}"{did_you_mean(method, solvers.METHODS)}; '
                            f"use one of {', '.join(solvers.METHODS)}")


def _labels(labels: Sequence[str] | str, what: str) -> tuple[str, ...]:
    out = (labels,) if isinstance(labels, str) else tuple(labels)
    if not out:
        raise AnalysisError(f"give at least one of {what}")
    return out


def transmitted_forces(system: System, frequencies_hz: ArrayLike,
                       inputs: str | Mapping[str, complex],
                       isolators: Sequence[str] | None = None, *,
                       method: str = "auto", plan: Plan | None = None) -> TransmittedForces:
    """Forces and moments that each grounded isolator applies to the foundation.

    Parameters
    ----------
    system : System
    frequencies_hz : (nfreq,) array_like
    inputs : str or mapping of str to complex
        A unit load label (``"machine.Fz"``), or a load case: labels with
        complex amplitudes, e.g. ``{"machine.Fz": 1.0, "machine.Mx": 0.5j}``
        (one input column, the sum).
    isolators : sequence of str, optional
        Only these grounded isolators (memory and time grow with their
        number); default all of them.
    method : {"auto", "direct", "modal", "complex-modal", "condensed", "sparse"}
        The solver path (:mod:`vibiso.engine.solvers`).

    Returns
    -------
    TransmittedForces
        For each isolator whose ``body_b`` is the ground: ``Z_e(w) d``, its
        complex stiffness ``K (1 + i eta sign(w)) + i w C`` (or its frequency
        table's) times its deflection, the force on the ground: the opposite
        of the isolator's force on its body_a, ``-Z_e(w) d``.
    """
    plan = plan_for(system, plan)
    _check_method(method)
    excitation = _excitation(inputs)
    load = sum(amp * load_vector(system, label) for label, amp in excitation.items())
    grounded = [iso for iso in system.isolators if iso.grounded]
    if not grounded:
        raise AnalysisError("the model has no isolator to the ground (body_b = \"ground\")")
    if isolators is not None:
        names = [iso.name for iso in grounded]
        grounded = [grounded[_index(names, name, "grounded isolator")]
                    for name in _labels(isolators, "isolators")]
    freq = frequency_grid(frequencies_hz)
    force_map = elements.ground_force_map(system, grounded)
    observed, used = solvers.solve(system, freq, np.asarray(load, dtype=complex)[:, None],
                                   force_map.observe, method, plan=plan)
    values = force_map.forces(angular(freq), observed)[..., 0]
    return TransmittedForces(frequencies_hz=freq, values=values,
                             isolators=tuple(iso.name for iso in grounded),
                             points=np.array([iso.force_points[1] for iso in grounded]),
                             excitation=excitation, method=used)


def _excitation(inputs: str | Mapping[str, complex]) -> dict[str, complex]:
    """A load case as label to complex amplitude, every amplitude finite."""
    if isinstance(inputs, str):
        return {inputs: 1.0 + 0j}
    if not isinstance(inputs, Mapping) or not inputs:
        raise AnalysisError("give at least one input: a load label or a mapping of labels "
                            "to complex amplitudes")
    out = {}
    for label, amp in inputs.items():
        try:
            value = complex(amp)
        except (TypeError, ValueError):
            raise AnalysisError(f'input "{label}": expected a (complex) number, got '
                                f"{amp!r}") from None
        if not np.isfinite(value):
            raise AnalysisError(f'input "{label}": the amplitude must be finite, got {amp!r}')
        out[label] = value
    return out


def grounded_forces(grounded: Sequence, omega: NDArray[np.float64],
                    deflections: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """``(nfreq, ngrounded, 6, nloads)`` global force on the ground of grounded isolators.

    ``deflections`` are their local deflections, ``(nfreq, ngrounded, 6, nloads)``;
    each force on the ground, ``Z_e(w) d``, the opposite of the force on body_a
    (:func:`vibiso.engine.elements.isolator_forces`), is turned to global axes.
    """
    on_a = elements.isolator_forces(grounded, omega, deflections)
    rotations = np.array([block_rotation(iso.axes) for iso in grounded]).reshape(-1, 6, 6)
    return -(rotations[None] @ on_a)


@dataclass(frozen=True, eq=False)
class TransmittedSummary:
    """The reduced quantities of the forces on the foundation, per frequency.

    Attributes
    ----------
    frequencies_hz : (nfreq,) ndarray
    summed_magnitude : (nfreq, 6) ndarray
        Sum over the isolators of ``|Fx|`` ... ``|Mz|`` (the paper's Figure 9
        quantity is the ``Fz`` column).
    resultant : (nfreq, 6) complex ndarray
        Total force and moment on the foundation about ``about``.
    isolators : tuple of str
    about : (3,) ndarray
    method : str
    """

    frequencies_hz: NDArray[np.float64]
    summed_magnitude: NDArray[np.float64]
    resultant: NDArray[np.complex128]
    isolators: tuple[str, ...]
    about: NDArray[np.float64]
    method: str


def transmitted_summary(system: System, frequencies_hz: ArrayLike,
                        inputs: str | Mapping[str, complex],
                        isolators: Sequence[str] | None = None, *,
                        about: ArrayLike = (0.0, 0.0, 0.0), method: str = "auto",
                        chunk: int = 500, plan: Plan | None = None) -> TransmittedSummary:
    """Summed and resultant forces on the foundation, computed ``chunk`` frequencies at
    a time so that memory does not grow with the number of isolators times frequencies.

    Parameters are those of :func:`transmitted_forces`, plus ``about`` (the
    reference point of the resultant moment) and ``chunk``.
    """
    plan = plan_for(system, plan)
    freq = frequency_grid(frequencies_hz)
    if chunk < 1:
        raise AnalysisError(f"chunk must be >= 1, got {chunk}")
    summed = np.empty((len(freq), 6))
    resultant = np.empty((len(freq), 6), dtype=complex)
    elements.warn_outside_tables(system.isolators, freq)  # once for the whole grid
    if method == "auto":  # one path for the whole grid, as the full result would take
        _check_method(method)
        grounded = sum(1 for iso in system.isolators if iso.grounded) if isolators is None \
            else len(_labels(isolators, "isolators"))
        method = solvers.choose_method(system, freq, nout=6 * grounded, nin=1, plan=plan)
    for start in range(0, len(freq), chunk):
        part = slice(start, start + chunk)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FrequencyTableWarning)
            forces = transmitted_forces(system, freq[part], inputs, isolators, method=method,
                                        plan=plan)
        summed[part] = np.abs(forces.values).sum(axis=1)
        resultant[part] = forces.resultant(about)
    return TransmittedSummary(frequencies_hz=freq, summed_magnitude=summed, resultant=resultant,
                              isolators=forces.isolators, about=np.asarray(about, dtype=float),
                              method=forces.method)
