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
import scipy.sparse
from numpy.typing import ArrayLike, NDArray

from ..engine import elements, solvers
from ..engine.modes import solve_modes
from ..engine.plan import Plan, plan_for
from ..engine.solvers import check_static
from ..errors import AnalysisError, FrequencyTableWarning, did_you_mean
from ..model.labels import DOF_NAMES, LOAD_NAMES, label_index, load_index
from ..model.units import angular
from .harmonic import HarmonicResponse

if TYPE_CHECKING:
    from ..engine.modes import Modes
    from ..model.system import System

__all__ = ["FrequencyResponse", "TransmittedForces", "frf", "transmitted_forces",
           "load_vector", "load_resultant", "default_frequencies", "frequency_grid",
           "check_static", "TransmittedSummary", "transmitted_summary", "KINDS",
           "model_frequencies", "default_excitation", "default_outputs",
           "frf_and_transmitted_summary"]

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
        return self.values[:, :, label_index(self.components, name, "component")]

    def summed_magnitude(self, name: str = "Fz") -> NDArray[np.float64]:
        """``(nfreq,)`` sum over isolators of ``|component|``: the paper's Figures 9 and 10."""
        return np.abs(self.component(name)).sum(axis=1)

    def resultant(self, about: ArrayLike = (0.0, 0.0, 0.0)) -> NDArray[np.complex128]:
        """``(nfreq, 6)`` total force and moment on the foundation about the point ``about``."""
        return _resultant(self.values, self.points, about)



def load_vector(system: System, label: str) -> NDArray[np.float64]:
    """``(ndof,)`` generalised load of a unit load ``"<body>.Fx|Fy|Fz|Mx|My|Mz"`` at a CoG."""
    out = np.zeros(system.ndof)
    out[load_index(list(system.body_index), label)] = 1.0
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


def model_frequencies(system: System, *, modes: Modes | None = None,
                      points_per_decade: int = 200,
                      plan: Plan | None = None) -> NDArray[np.float64]:
    """The default frequency grid of an analysis of ``system``.

    :func:`default_frequencies` of the system's natural frequencies and its
    ``[[forcing]]`` entries' frequencies: the grid the report and the command
    line use when none is given.

    Parameters
    ----------
    system : System
    modes : Modes, optional
        The system's modes, if already computed (they must span every mode).
    points_per_decade : int
    plan : Plan, optional
        The system's solver plan, which solves the modes when they are not given.
    """
    modes = solve_modes(system, plan=plan) if modes is None else modes
    return default_frequencies(modes.frequencies_hz, [f.frequency_hz for f in system.forcing],
                               points_per_decade)


def _ordinary_bodies(system: System) -> list[str]:
    return [b.name for b in system.bodies if b.intermediate_of is None]


def default_excitation(system: System, *, combined: bool = False
                       ) -> dict[str, dict[str, complex]]:
    """The model's own excitation: the default of every analysis that takes loads.

    Each ``[[forcing]]`` entry's load case, amplitude included, named by the
    entry; for a model with no forcing entry, a unit load for each of ``Fx``
    ... ``Mz`` at the CoG of each body that is not an intermediate mass, named
    by its label.  The analyses use it as follows:

    - :func:`frf`: one unit input for each load label that appears (the
      labels, not the amplitudes, of the forcing entries);
    - :func:`~vibiso.analysis.excitation.load_response`: one named input
      column per load case;
    - the analyses of one load case (:func:`transmitted_forces`,
      :func:`transmitted_summary`,
      :func:`~vibiso.analysis.foundation.foundation_response`,
      :func:`~vibiso.analysis.foundation.insertion_loss`,
      :func:`~vibiso.analysis.foundation.insertion.rigid_insertion_loss`):
      all the cases applied together, in phase (``combined=True``).

    Parameters
    ----------
    system : System
    combined : bool
        Return one load case, ``{"model loads": {label: amplitude}}``, the
        sum of all of them.

    Returns
    -------
    dict of str to dict of str to complex
        Load case name to ``{load label: complex amplitude}``.
    """
    if system.forcing:
        cases = {f.name: f.excitation for f in system.forcing}
    else:
        cases = {f"{b}.{n}": {f"{b}.{n}": 1.0 + 0j}
                 for b in _ordinary_bodies(system) for n in LOAD_NAMES}
    if not cases:
        raise AnalysisError("the model has no [[forcing]] entry and no body that is not an "
                            "intermediate mass: give the loads")
    if not combined:
        return cases
    total: dict[str, complex] = {}
    for case in cases.values():
        for label, amp in case.items():
            total[label] = total.get(label, 0j) + amp
    return {"model loads": total}


def _default_inputs(system: System) -> tuple[str, ...]:
    """The unit inputs of :func:`default_excitation`: every load label, once, in order."""
    cases = default_excitation(system)
    return tuple(dict.fromkeys(label for case in cases.values() for label in case))


def _default_load_case(system: System) -> dict[str, complex]:
    """The one load case of :func:`default_excitation` with ``combined=True``."""
    return default_excitation(system, combined=True)["model loads"]


def default_outputs(system: System) -> tuple[str, ...]:
    """The DOF labels of every body that is not an intermediate mass: the default outputs."""
    return tuple(f"{b}.{d}" for b in _ordinary_bodies(system) for d in DOF_NAMES)


def frequency_grid(values: ArrayLike, key: str = "frequencies_hz", *,
                   positive: bool = False) -> NDArray[np.float64]:
    """A checked 1-D grid of frequencies (or speeds): finite, >= 0 (> 0 if ``positive``).

    The one check of a grid: every analysis runs it on the grid it is given, the CLI on
    its ``START:STOP:N``, and the engine's :func:`~vibiso.engine.solvers.solve` trusts it.
    """
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise AnalysisError(f"{key} must be a non-empty 1-D array, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0) or (positive and np.any(arr == 0)):
        raise AnalysisError(f"{key} must be finite and {'> 0' if positive else '>= 0'}")
    return arr


def frf(system: System, frequencies_hz: ArrayLike | None = None,
        inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None, *,
        kind: str = "receptance",
        method: str = "auto", plan: Plan | None = None) -> FrequencyResponse:
    """Frequency response functions between unit loads at CoGs and DOFs.

    Parameters
    ----------
    system : System
    frequencies_hz : (nfreq,) array_like, optional
        Hz, >= 0 (0 Hz gives the static flexibility; an error for a model
        with rigid-body modes); default :func:`model_frequencies`.
    inputs : sequence of str, optional
        Unit loads ``"<body>.Fx"`` ... ``"<body>.Mz"`` at the body's CoG;
        default every load label of :func:`default_excitation`.
    outputs : sequence of str, optional
        DOF labels, e.g. ``"machine.z"``, ``"I1.mass.rx"``; default
        :func:`default_outputs`, the DOFs of every body that is not an
        intermediate mass.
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
    inputs = _default_inputs(system) if inputs is None else inputs
    outputs = default_outputs(system) if outputs is None else outputs
    if frequencies_hz is None:
        frequencies_hz = model_frequencies(system, plan=plan)
    inputs, outputs = _labels(inputs, "inputs"), _labels(outputs, "outputs")
    rows = [label_index(system.dof_labels, label, "output") for label in outputs]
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


def transmitted_forces(system: System, frequencies_hz: ArrayLike | None = None,
                       inputs: str | Mapping[str, complex] | None = None,
                       isolators: Sequence[str] | None = None, *,
                       method: str = "auto", plan: Plan | None = None) -> TransmittedForces:
    """Forces and moments that each grounded isolator applies to the foundation.

    Parameters
    ----------
    system : System
    frequencies_hz : (nfreq,) array_like, optional
        Default :func:`model_frequencies`.
    inputs : str or mapping of str to complex, optional
        A unit load label (``"machine.Fz"``), or a load case: labels with
        complex amplitudes, e.g. ``{"machine.Fz": 1.0, "machine.Mx": 0.5j}``
        (one input column, the sum); default the model's loads together
        (:func:`default_excitation` with ``combined=True``).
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
    inputs = _default_load_case(system) if inputs is None else inputs
    excitation = _excitation(inputs)
    load = _load(system, excitation)
    grounded = _grounded(system, isolators)
    if frequencies_hz is None:
        frequencies_hz = model_frequencies(system, plan=plan)
    freq = frequency_grid(frequencies_hz)
    force_map = elements.ground_force_map(system, grounded)
    observed, used = solvers.solve(system, freq, load[:, None], force_map.observe, method,
                                   plan=plan)
    values = force_map.forces(angular(freq), observed)[..., 0]
    return TransmittedForces(frequencies_hz=freq, values=values,
                             isolators=tuple(iso.name for iso in grounded),
                             points=np.array([iso.force_points[1] for iso in grounded]),
                             excitation=excitation, method=used)


def _resultant(values: NDArray[np.complex128], points: NDArray[np.float64],
               about: ArrayLike) -> NDArray[np.complex128]:
    """``(..., nfreq, 6)`` total force and moment about ``about`` of the forces ``values``,
    ``(..., nfreq, nisolators, 6)``, at ``points``."""
    arms = points - np.asarray(about, dtype=float)
    forces, moments = values[..., :3], values[..., 3:]
    total_moment = (moments + np.cross(arms, forces)).sum(axis=-2)
    return np.concatenate([forces.sum(axis=-2), total_moment], axis=-1)


def _load(system: System, excitation: Mapping[str, complex]) -> NDArray[np.complex128]:
    """``(ndof,)`` the generalised load of a load case."""
    load = sum(amp * load_vector(system, label) for label, amp in excitation.items())
    return np.asarray(load, dtype=complex)


def _grounded(system: System, isolators: Sequence[str] | None) -> list:
    """The grounded isolators, or those of them named in ``isolators``, in that order."""
    grounded = [iso for iso in system.isolators if iso.grounded]
    if not grounded:
        raise AnalysisError("the model has no isolator to the ground (body_b = \"ground\")")
    if isolators is not None:
        names = [iso.name for iso in grounded]
        grounded = [grounded[label_index(names, name, "grounded isolator")]
                    for name in _labels(isolators, "isolators")]
    return grounded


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


def transmitted_summary(system: System, frequencies_hz: ArrayLike | None = None,
                        inputs: str | Mapping[str, complex]
                        | Sequence[str | Mapping[str, complex]] | None = None,
                        isolators: Sequence[str] | None = None, *,
                        about: ArrayLike = (0.0, 0.0, 0.0), method: str = "auto",
                        chunk: int = 500, plan: Plan | None = None
                        ) -> TransmittedSummary | tuple[TransmittedSummary, ...]:
    """Summed and resultant forces on the foundation, computed ``chunk`` frequencies at
    a time so that memory does not grow with the number of isolators times frequencies.

    Parameters are those of :func:`transmitted_forces`, plus ``about`` (the
    reference point of the resultant moment) and ``chunk``; the defaults are
    those of :func:`transmitted_forces`.  ``inputs`` may also be a sequence of
    inputs (load labels or load cases): they are solved together, in one solve
    per chunk, and a tuple of one summary per input is returned, each what that
    input alone gives.
    """
    plan = plan_for(system, plan)
    inputs = _default_load_case(system) if inputs is None else inputs
    if frequencies_hz is None:
        frequencies_hz = model_frequencies(system, plan=plan)
    if isinstance(inputs, (str, Mapping)):
        several, cases = False, [_excitation(inputs)]
    else:
        several, cases = True, [_excitation(case) for case in _inputs(inputs)]
    _check_method(method)
    grounded = _grounded(system, isolators)
    freq = frequency_grid(frequencies_hz)
    _, out, _ = _summaries(system, freq, cases, grounded, [], about, method, chunk, plan)
    return out if several else out[0]


def frf_and_transmitted_summary(system: System, frequencies_hz: ArrayLike,
                                inputs: Sequence[str], outputs: Sequence[str], *,
                                about: ArrayLike = (0.0, 0.0, 0.0), method: str = "auto",
                                chunk: int = 500, plan: Plan | None = None
                                ) -> tuple[FrequencyResponse, tuple[TransmittedSummary, ...]]:
    """The receptances ``frf(system, frequencies_hz, inputs, outputs)`` and the
    :func:`transmitted_summary` of each input, from one solve per ``chunk`` frequencies
    that observes both (the design report's response step).

    Parameters are those of :func:`frf` and :func:`transmitted_summary`.  A model
    with no isolator to the ground has no summaries (an empty tuple).
    """
    plan = plan_for(system, plan)
    _check_method(method)
    inputs, outputs = _labels(inputs, "inputs"), _labels(outputs, "outputs")
    rows = [label_index(system.dof_labels, label, "output") for label in outputs]
    cases = [_excitation(label) for label in inputs]
    freq = frequency_grid(frequencies_hz)
    grounded = [iso for iso in system.isolators if iso.grounded]
    values, summaries, used = _summaries(system, freq, cases, grounded, rows, about, method,
                                         chunk, plan)
    return FrequencyResponse(frequencies_hz=freq, values=values, outputs=outputs, inputs=inputs,
                             kind="receptance", method=used), summaries


def _summaries(system: System, freq: NDArray[np.float64], cases: list[dict[str, complex]],
               grounded: list, rows: list[int], about: ArrayLike, method: str, chunk: int,
               plan: Plan) -> tuple[NDArray[np.complex128], tuple[TransmittedSummary, ...], str]:
    """``(nfreq, nrows, ncases)`` the DOFs ``rows``, the summary of the forces of
    ``grounded`` for every load case (none without ``grounded``) and the solver path: one
    solve of them all per ``chunk`` frequencies, on one path for the whole grid (as the
    full result would take)."""
    if chunk < 1:
        raise AnalysisError(f"chunk must be >= 1, got {chunk}")
    loads = np.column_stack([_load(system, case) for case in cases])
    force_map = elements.ground_force_map(system, grounded) if grounded else None
    select = scipy.sparse.csr_matrix((np.ones(len(rows)), (np.arange(len(rows)), rows)),
                                     shape=(len(rows), system.ndof))
    observe = select if force_map is None else force_map.observe if not rows else \
        scipy.sparse.vstack([select, force_map.observe]).tocsr()
    nout, nin, nf = len(rows), len(cases), len(freq)
    receptance = np.empty((nf, nout, nin), dtype=complex)
    summed = np.empty((nin, nf, 6))
    resultant = np.empty((nin, nf, 6), dtype=complex)
    points = np.array([iso.force_points[1] for iso in grounded]).reshape(-1, 3)
    elements.warn_outside_tables(system.isolators, freq)  # once for the whole grid
    if method == "auto":
        method = solvers.choose_method(system, freq, nout=observe.shape[0], nin=nin, plan=plan)
    used = "-"
    for start in range(0, nf, chunk):
        part = slice(start, start + chunk)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FrequencyTableWarning)
            observed, used = solvers.solve(system, freq[part], loads, observe, method, plan=plan)
        receptance[part] = observed[:, :nout]
        if force_map is None:
            continue
        # (ninputs, nchunk, ngrounded, 6): each input's forces, as transmitted_forces's values
        forces = np.moveaxis(force_map.forces(angular(freq[part]), observed[:, nout:]), 3, 0)
        summed[:, part] = np.abs(forces).sum(axis=2)
        resultant[:, part] = _resultant(forces, points, about)
    names = tuple(iso.name for iso in grounded)
    summaries = () if force_map is None else tuple(
        TransmittedSummary(frequencies_hz=freq, summed_magnitude=summed[n],
                           resultant=resultant[n], isolators=names,
                           about=np.asarray(about, dtype=float), method=used)
        for n in range(nin))
    return receptance, summaries, used


def _inputs(inputs: object) -> list:
    """Several inputs as a list; an AnalysisError if there are none."""
    if not isinstance(inputs, Sequence) or not inputs:
        raise AnalysisError("give at least one input: a load label or a mapping of labels "
                            "to complex amplitudes, or a sequence of them")
    return list(inputs)
