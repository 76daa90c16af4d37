"""Everything the design report shows, computed once by the public analyses.

The report draws these numbers and nothing else, so its curves are the API's:
to the last digit on the paper's examples (tests/report/test_report.py); the response
step solves every unit load at once
(:func:`~vibiso.analysis.response.frf_and_transmitted_summary`), which on another solver
path can differ from one-load calls by rounding.  What is computed is bounded whatever the model's
size (:func:`default_max_modes`, :data:`RESPONSE_BODIES`), and :attr:`ReportData.left_out`
says what was left out.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from .. import (
    EffectiveMass,
    ForcingCheck,
    FrequencyResponse,
    Modes,
    Plan,
    TransmittedSummary,
    check_forcing,
    effective_mass,
    solve_modes,
    solve_static,
    strain_energy,
)
from ..analysis.response import default_frequencies, frf_and_transmitted_summary
from ..errors import AnalysisError, ModelError
from ..model import coerce
from ..model.labels import DOF_NAMES, LOAD_NAMES
from ..version import version
from . import decoupling, foundation, shock
from .section import Section

if TYPE_CHECKING:
    from ..analysis.static import StaticResult
    from ..model.system import System

__all__ = ["ReportData", "collect", "STEPS", "SECTIONS", "DETAIL_DOF", "RESPONSE_BODIES",
           "default_max_modes", "SOLVE_ENTRIES", "response_bodies", "STRUTS"]

#: The functions that give the sections analyses add, in page order: each
#: ``section(system, plan) -> Section | None`` (vibiso.report.section), sharing the
#: report's one solver plan.
SECTIONS: tuple[Callable[[System, Plan], Section | None], ...] = (
    foundation.section, shock.section, decoupling.section)

#: Names of the steps :func:`collect` reports through ``on_step``.
STEPS = ("modes", "static", "forcing", "frequency response", "other analyses")
#: Models with at most this many DOFs show every mode and every DOF by default.
DETAIL_DOF = 120
#: The FRF and transmitted-force figures are drawn for at most this many ordinary
#: bodies (the heaviest), so that the page stays small for a model of many bodies.
RESPONSE_BODIES = 12
#: The 3D view draws at most this many isolators (evenly through the model's order).
STRUTS = 2500
#: Complex entries of the outputs of one solve of the response step (frequencies are
#: taken that many at a time), so that memory does not grow with the model.
SOLVE_ENTRIES = 4_000_000


def default_max_modes(system: System) -> int:
    """How many modes the report shows unless told: all of a model of at most
    :data:`DETAIL_DOF` DOFs, else six per ordinary body, at least 30 and at most
    :data:`DETAIL_DOF` (the rigid-body-like modes of the bodies on their mounts come
    first; the intermediate masses' own modes lie above them)."""
    if system.ndof <= DETAIL_DOF:
        return system.ndof
    ordinary = sum(b.intermediate_of is None for b in system.bodies)
    return min(system.ndof, max(30, min(6 * ordinary, DETAIL_DOF)))


@dataclass(frozen=True, eq=False)
class ReportData:
    """The analyses behind one report.

    Attributes
    ----------
    system : System
    source_name : str
        The model file's name, or "(in memory)".
    source_sha256 : str or None
        SHA-256 of the model file's bytes.
    version : str
        The vibiso version that computed it.
    modes : Modes
    effective_mass : EffectiveMass
    strain_energy : (nisolators, nmodes) ndarray
    static : tuple of StaticResult, or None
    static_error : str or None
        Why there is no static result (a model with rigid-body modes).
    forcing : tuple of ForcingCheck
    frequencies_hz : (nfreq,) ndarray
    transmitted : dict of str to TransmittedSummary
        The summed and resultant forces on the foundation for the six unit loads
        of each of :attr:`response_bodies`, keyed by load label.
    frf : FrequencyResponse or None
        Receptances from the six unit loads of every one of :attr:`response_bodies`
        to their six DOFs (one solve).
    sections : tuple of Section
        What the analyses of :data:`SECTIONS` add, for those the model defines.
    response_bodies : tuple of str
        The bodies whose responses are drawn: every ordinary body, or the
        :data:`RESPONSE_BODIES` heaviest.
    total_modes : int
        How many modes the model has (its DOFs); ``len(modes)`` of them are shown.
    left_out : tuple of str
        Sentences saying what the page leaves out and how to get it.
    """

    system: System
    source_name: str
    source_sha256: str | None
    version: str
    modes: Modes
    effective_mass: EffectiveMass
    strain_energy: NDArray[np.float64]
    static: tuple[StaticResult, ...] | None
    static_error: str | None
    forcing: tuple[ForcingCheck, ...]
    frequencies_hz: NDArray[np.float64]
    transmitted: dict[str, TransmittedSummary]
    frf: FrequencyResponse | None
    sections: tuple[Section, ...] = ()
    response_bodies: tuple[str, ...] = ()
    total_modes: int = 0
    left_out: tuple[str, ...] = ()

    @property
    def main_bodies(self) -> list[str]:
        """Bodies that are not intermediate masses of two-stage isolators."""
        return [b.name for b in self.system.bodies if b.intermediate_of is None]


def collect(system: System, *, source: str | Path | None = None,
            frequencies_hz: NDArray[np.float64] | None = None,
            on_step: Callable[[str], None] | None = None,
            max_modes: int | None = None,
            max_frequency_hz: float | None = None) -> ReportData:
    """Run every analysis the report shows.

    Parameters
    ----------
    system : System
    source : path, optional
        The model file, for the report's name and hash.
    frequencies_hz : (nfreq,) array_like, optional
        The grid of the FRF and transmissibility plots; default
        :func:`vibiso.analysis.response.default_frequencies`.
    on_step : callable, optional
        Called with each name of :data:`STEPS` once that step is done
        (a progress bar's hook).
    max_modes : int, optional
        Show at most this many modes, the lowest. Without this and
        ``max_frequency_hz``, :func:`default_max_modes`.
    max_frequency_hz : float, optional
        Show only the modes up to this frequency (Hz).

    Returns
    -------
    ReportData
    """
    from ..model.system import System

    if not isinstance(system, System):
        raise ModelError(f"expected a vibiso.System, got {type(system).__name__}", key="system")
    if on_step is not None and not callable(on_step):
        raise ModelError(f"expected a function of the step's name, got {on_step!r}",
                         key="on_step")
    if frequencies_hz is not None:
        frequencies_hz = coerce.as_float_array(frequencies_hz, "frequencies_hz")
    max_modes, max_frequency_hz = _limits(system, max_modes, max_frequency_hz)
    name, digest = "(in memory)", None
    if source is not None:
        try:
            source_bytes = Path(source).read_bytes()
        except (OSError, TypeError) as err:
            raise ModelError(f"cannot read the model file {str(source)!r}: "
                             f"{getattr(err, 'strerror', None) or err}", key="source") from None
        name, digest = Path(source).name, hashlib.sha256(source_bytes).hexdigest()
    step = on_step or (lambda name: None)
    plan = Plan(system)  # one plan for every analysis of the page
    if max_modes >= system.ndof and max_frequency_hz is None:
        modes = solve_modes(system, plan=plan)
    else:
        modes = solve_modes(system, n=max_modes, fmax=max_frequency_hz, plan=plan)
    if not len(modes):
        raise AnalysisError(f"no mode is at or below max_frequency_hz = {max_frequency_hz:g} "
                            "Hz; give a higher one")
    mass = effective_mass(system, modes, plan=plan)
    energy = strain_energy(system, modes, plan=plan)
    step("modes")
    try:
        static, static_error = solve_static(system, plan=plan), None
    except AnalysisError as err:
        static, static_error = None, str(err)
    step("static")
    forcing = check_forcing(system, plan=plan)
    step("forcing")
    if frequencies_hz is None:
        frequencies_hz = default_frequencies(modes.frequencies_hz,
                                             [c.forcing.frequency_hz for c in forcing])
    freq = np.asarray(frequencies_hz, dtype=float)
    bodies = response_bodies(system)
    frf, transmitted = _responses(system, freq, bodies, plan)
    step("frequency response")
    sections = tuple(s for s in (make(system, plan) for make in SECTIONS) if s is not None)
    step("other analyses")
    return ReportData(system=system, source_name=name, source_sha256=digest,
                      version=version(), modes=modes, effective_mass=mass,
                      strain_energy=energy, static=static, static_error=static_error,
                      forcing=forcing, frequencies_hz=freq, transmitted=transmitted, frf=frf,
                      sections=sections, response_bodies=bodies, total_modes=system.ndof,
                      left_out=_left_out(system, modes, bodies, max_modes,
                                         max_frequency_hz))


def _limits(system: System, max_modes: object, max_frequency_hz: object
            ) -> tuple[int, float | None]:
    """The checked mode limits, the default count where neither is given."""
    if max_modes is not None:
        if isinstance(max_modes, bool) or not isinstance(max_modes, (int, np.integer)) \
                or max_modes < 1:
            raise ModelError(f"expected a whole number of modes >= 1, got {max_modes!r}",
                             key="max_modes")
        max_modes = min(int(max_modes), system.ndof)
    if max_frequency_hz is not None:
        max_frequency_hz = coerce.as_scalar(max_frequency_hz, "max_frequency_hz",
                                            minimum=0.0, strict=True)
    if max_modes is None:
        max_modes = system.ndof if max_frequency_hz is not None else default_max_modes(system)
    return max_modes, max_frequency_hz


def response_bodies(system: System) -> tuple[str, ...]:
    """Every ordinary body, or the :data:`RESPONSE_BODIES` heaviest in model order."""
    ordinary = [b for b in system.bodies if b.intermediate_of is None]
    if len(ordinary) > RESPONSE_BODIES:
        heaviest = sorted(ordinary, key=lambda b: -b.mass)[:RESPONSE_BODIES]
        ordinary = [b for b in ordinary if b in heaviest]
    return tuple(b.name for b in ordinary)


def _responses(system: System, freq: NDArray[np.float64], bodies: tuple[str, ...], plan: Plan
               ) -> tuple[FrequencyResponse | None, dict[str, TransmittedSummary]]:
    """The receptances and the summed forces on the foundation for every unit load of
    ``bodies``: all loads in one solve that observes the bodies' DOFs and the grounded
    isolators' forces (:func:`vibiso.analysis.response.frf_and_transmitted_summary`), a
    chunk of frequencies at a time so that the isolators' forces for every load need not
    all be held at once."""
    if not bodies:
        return None, {}
    inputs = tuple(f"{b}.{n}" for b in bodies for n in LOAD_NAMES)
    outputs = tuple(f"{b}.{d}" for b in bodies for d in DOF_NAMES)
    grounded = sum(iso.grounded for iso in system.isolators)
    # the DOFs, and up to two six-row blocks per isolator (stiffness, damping), per load
    chunk = max(1, SOLVE_ENTRIES // ((len(outputs) + 12 * grounded) * len(inputs)))
    frf, summaries = frf_and_transmitted_summary(system, freq, inputs, outputs, chunk=chunk,
                                                 plan=plan)
    return frf, dict(zip(inputs, summaries))


def _left_out(system: System, modes: Modes, bodies: tuple[str, ...], max_modes: int,
              max_frequency_hz: float | None) -> tuple[str, ...]:
    """What the page does not show, and the option or command that shows it."""
    out = []
    if len(modes) < system.ndof:
        limit = (f"up to {max_frequency_hz:g} Hz" if max_frequency_hz is not None
                 and len(modes) < max_modes else f"the lowest {len(modes)}")
        out.append(f"Modes: {len(modes)} of the model's {system.ndof} are shown ({limit}, "
                   f"{modes.frequencies_hz[-1]:.4g} Hz and below). More with "
                   "<code>vibiso report --max-modes N</code> or <code>--max-frequency HZ</code> "
                   "(<code>write_report(..., max_modes=, max_frequency_hz=)</code>); every "
                   "mode from <code>solve_modes(system)</code>.")
    ordinary = [b.name for b in system.bodies if b.intermediate_of is None]
    if len(bodies) < len(ordinary):
        out.append(f"Responses: the FRFs and forces on the foundation are drawn for the "
                   f"{len(bodies)} heaviest of the {len(ordinary)} bodies; for another body, "
                   "<code>vibiso frf</code> and <code>vibiso transmitted</code> with "
                   "<code>--input BODY.Fz</code>.")
    if len(system.isolators) > STRUTS:
        out.append(f"3D view: {STRUTS} of the {len(system.isolators)} isolators are drawn, "
                   "evenly through the model's order; the model file has them all.")
    return tuple(out)
