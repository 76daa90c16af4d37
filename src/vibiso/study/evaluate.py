"""One design of a study: build it, analyse it, and score it against the study.

Every study (sweep, optimisation, tolerance analysis) is many calls of
:func:`evaluate`, each independent of the others, so that they can run in any
order, in any process (:mod:`vibiso.study.runner`), and give the same numbers.
A design that fails to build or analyse gives an :class:`Evaluation` with its
``error`` set instead of raising, so that the study goes on.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from ..analysis.decoupling import purity
from ..analysis.forcing import check_forcing
from ..analysis.static import solve_static
from ..engine.modes import Modes, solve_modes
from ..engine.plan import Plan
from ..errors import VibisoError, VibisoWarning
from .catalogue import apply_part
from .spec import Study

if TYPE_CHECKING:
    from ..model.system import System

__all__ = ["DesignModel", "Evaluation", "Perturbation", "evaluate", "evaluate_system",
           "build_design", "perturb"]


@runtime_checkable
class DesignModel(Protocol):
    """What a study needs of a model: named parameters and the system they build.

    :class:`vibiso.ParametrisedModel` (a model file with ``[parameters]``) is one.
    """

    @property
    def parameters(self) -> Mapping[str, float]: ...

    def system(self, values: Mapping[str, float] | None = None) -> System: ...


@dataclass(frozen=True, eq=False)
class Perturbation:
    """One sample of a tolerance analysis: the scatter applied to a design.

    Attributes
    ----------
    stiffness : (nisolators,) ndarray
        Factor on each isolator's stiffness (1 = nominal), in the system's order.
    mass : (nbodies,) ndarray
        Factor on each body's mass and inertia.
    cog : (nbodies, 3) ndarray
        Shift of each body's CoG (m).
    position : (nisolators, 3) ndarray
        Shift of each isolator's attachment points (m).
    """

    stiffness: NDArray[np.float64]
    mass: NDArray[np.float64]
    cog: NDArray[np.float64]
    position: NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Evaluation:
    """What a study asks of one design.

    Attributes
    ----------
    values : dict of str to float
        Every parameter of the model, as used.
    parts : dict of str to str
        The catalogue part of each choice.
    frequencies_hz : (nmodes,) ndarray
        The elastic natural frequencies (rigid-body modes left out).
    purity : dict of str to float
        For each ``decouple`` DOF, the share of kinetic energy in that DOF of the
        mode it dominates most, in the objective's frame
        (:func:`vibiso.analysis.decoupling.purity`).
    transmissibility : dict of str to float
        At each ``[[forcing]]`` frequency, when the study asks for it.
    max_deflection : float or None
        The largest static translation of any isolator in any load case (m).
    load_ratio : float or None
        The largest axial load over rated load.
    terms : dict of str to float
        Each objective term (unweighted).
    objective : float
        The weighted sum of ``terms`` (minimised); nan when the design failed.
    constraints : dict of str to float
        Each constraint's margin, >= 0 when it holds.
    error : str or None
        Why the design could not be evaluated.
    warnings : tuple of str
        Warnings raised while analysing it.
    method : str
        The eigen-solver of its modes.
    """

    values: dict[str, float]
    parts: dict[str, str] = field(default_factory=dict)
    frequencies_hz: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    purity: dict[str, float] = field(default_factory=dict)
    transmissibility: dict[str, float] = field(default_factory=dict)
    max_deflection: float | None = None
    load_ratio: float | None = None
    terms: dict[str, float] = field(default_factory=dict)
    objective: float = math.nan
    constraints: dict[str, float] = field(default_factory=dict)
    error: str | None = None
    warnings: tuple[str, ...] = ()
    method: str = ""

    @property
    def ok(self) -> bool:
        """The design was evaluated."""
        return self.error is None

    @property
    def feasible(self) -> bool:
        """Evaluated, and every constraint holds."""
        return self.ok and all(m >= 0 for m in self.constraints.values())

    def to_dict(self) -> dict:
        """The evaluation as JSON-ready values."""
        return {"values": dict(self.values), "parts": dict(self.parts),
                "frequencies_hz": [float(f) for f in self.frequencies_hz],
                "purity": dict(self.purity), "transmissibility": dict(self.transmissibility),
                "max_deflection": self.max_deflection, "load_ratio": self.load_ratio,
                "terms": dict(self.terms), "objective": self.objective,
                "constraints": dict(self.constraints), "feasible": self.feasible,
                "error": self.error, "warnings": list(self.warnings)}


def build_design(model: DesignModel, study: Study, values: Mapping[str, float] | None = None,
                 parts: Mapping[str, str] | None = None,
                 perturbation: Perturbation | None = None) -> System:
    """The system of one design: the model at ``values``, with ``parts`` and ``perturbation``.

    Parameters
    ----------
    model : DesignModel
    study : Study
    values : mapping of str to float, optional
        Parameter values over the model's own.
    parts : mapping of str to str, optional
        The part number for each of the study's catalogue choices, by choice name.
    perturbation : Perturbation, optional

    Returns
    -------
    System
    """
    full = {**model.parameters, **(values or {})}
    system = model.system(full)
    if parts:
        chosen = {}
        for choice in study.choices:
            if choice.name in parts:
                part = choice.catalogue.part(parts[choice.name])
                chosen.update(dict.fromkeys(choice.isolators, part))
        system = dataclasses.replace(system, isolators=tuple(
            apply_part(iso, chosen[iso.name]) if iso.name in chosen else iso
            for iso in system.isolators))
    if perturbation is not None:
        system = perturb(system, perturbation)
    return system


def perturb(system: System, perturbation: Perturbation) -> System:
    """``system`` with the scatter of one tolerance sample applied."""
    p = perturbation
    bodies = tuple(dataclasses.replace(b, mass=b.mass * p.mass[n], inertia=b.inertia * p.mass[n],
                                       cog=b.cog + p.cog[n])
                   for n, b in enumerate(system.bodies))
    isolators = []
    for n, iso in enumerate(system.isolators):
        changes = {"stiffness": iso.stiffness * p.stiffness[n],
                   "point_a": iso.point_a + p.position[n]}
        if iso.point_b is not None:
            changes["point_b"] = iso.point_b + p.position[n]
        if iso.elastic_centre is not None:
            changes["elastic_centre"] = iso.elastic_centre + p.position[n]
        isolators.append(dataclasses.replace(iso, **changes))
    return dataclasses.replace(system, bodies=bodies, isolators=tuple(isolators))


def evaluate(model: DesignModel, study: Study, values: Mapping[str, float] | None = None,
             parts: Mapping[str, str] | None = None, *,
             perturbation: Perturbation | None = None) -> Evaluation:
    """Build and analyse one design and score it against ``study``.

    Parameters
    ----------
    model : DesignModel
    study : Study
    values : mapping of str to float, optional
        Parameter values over the model's own.
    parts : mapping of str to str, optional
        A part number for each catalogue choice (by choice name).
    perturbation : Perturbation, optional
        A tolerance sample.

    Returns
    -------
    Evaluation
        With ``error`` set, rather than raising, when the design cannot be built or
        analysed (a :class:`~vibiso.errors.VibisoError` or a failed solve).
    """
    full = {**{k: float(v) for k, v in model.parameters.items()},
            **{k: float(v) for k, v in (values or {}).items()}}
    parts = dict(parts or {})
    return _guarded(lambda: build_design(model, study, full, parts, perturbation), study,
                    full, parts)


def evaluate_system(system: System, study: Study, values: Mapping[str, float] | None = None,
                    parts: Mapping[str, str] | None = None, *,
                    perturbation: Perturbation | None = None) -> Evaluation:
    """:func:`evaluate` for a design already built (a tolerance sample of one design).

    Parameters
    ----------
    system : System
    study : Study
    values, parts : mapping, optional
        What the design was built from, recorded in the result.
    perturbation : Perturbation, optional
        Applied to ``system`` first.

    Returns
    -------
    Evaluation
    """
    full = {k: float(v) for k, v in (values or {}).items()}
    parts = dict(parts or {})
    return _guarded(lambda: system if perturbation is None else perturb(system, perturbation),
                    study, full, parts)


def _guarded(build, study: Study, full: dict[str, float], parts: dict[str, str]) -> Evaluation:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", VibisoWarning)
        try:
            result = _evaluate(build(), study, full, parts)
        except (VibisoError, np.linalg.LinAlgError, ArithmeticError) as err:
            result = Evaluation(values=full, parts=parts, error=f"{type(err).__name__}: {err}")
    messages = tuple(str(w.message) for w in caught if issubclass(w.category, VibisoWarning))
    return dataclasses.replace(result, warnings=messages)


def _evaluate(system: System, study: Study, full: dict[str, float],
              parts: dict[str, str]) -> Evaluation:
    objective, constraints = study.objective, study.constraints
    plan = Plan(system)  # one plan per design evaluation, shared by all its terms
    modes = solve_modes(system, plan=plan)
    freq = modes.frequencies_hz[modes.nrigid:]
    pure: dict[str, float] = {}
    if objective.decouple:
        share = purity(system, modes, objective.decouple, frame=objective.frame,
                       torque_axis=objective.torque_axis, plan=plan)
        pure = dict(zip(share.dofs, share.values.tolist()))
    forcing_hz = np.array([f.frequency_hz for f in system.forcing])
    transmissibility: dict[str, float] = {}
    if objective.transmitted is not None:
        transmissibility = _transmissibility(system, modes, objective.transmitted, plan)
    deflection = ratio = None
    needs_static = (objective.deflection or constraints.rated_load
                    or constraints.max_deflection not in (None, False))
    margins: dict[str, float] = {}
    if needs_static:
        deflection, ratio, own = _static(system, plan)
        if constraints.rated_load:
            margins["rated_load"] = 1.0 - ratio if ratio is not None else math.inf
        if constraints.max_deflection is True:
            margins["max_deflection"] = own
        elif constraints.max_deflection not in (None, False):
            margins["max_deflection"] = 1.0 - deflection / float(constraints.max_deflection)
    if constraints.min_hz is not None:
        margins["min_hz"] = float(freq.min()) / constraints.min_hz - 1.0
    if constraints.max_hz is not None:
        margins["max_hz"] = 1.0 - float(freq.max()) / constraints.max_hz
    if constraints.clear_of_forcing is not None:
        distance = np.abs(freq[:, None] / forcing_hz[None, :] - 1.0)
        margins["clear_of_forcing"] = float(distance.min()) - constraints.clear_of_forcing
    if constraints.min_purity is not None:
        margins["min_purity"] = min(pure.values()) - constraints.min_purity
    terms: dict[str, float] = {}
    if objective.decouple:
        terms["decouple"] = float(np.mean([1.0 - p for p in pure.values()]))
    if objective.frequencies is not None:
        if "below" in objective.frequencies:
            terms["frequencies"] = float(freq.max()) / objective.frequencies["below"]
        elif "above" in objective.frequencies:
            terms["frequencies"] = objective.frequencies["above"] / float(freq.min())
        else:
            terms["frequencies"] = -float(np.abs(np.log(freq[:, None] / forcing_hz)).min())
    if objective.transmitted is not None:
        terms["transmitted"] = float(sum(transmissibility.values()))
    if objective.deflection:
        assert deflection is not None  # objective.deflection needs the static solve above
        terms["deflection"] = 1e3 * float(deflection)
    total = float(sum(objective.weights.get(name, 1.0) * value for name, value in terms.items()))
    return Evaluation(values=full, parts=parts, frequencies_hz=freq, purity=pure,
                      transmissibility=transmissibility, max_deflection=deflection,
                      load_ratio=ratio, terms=terms, objective=total, constraints=margins,
                      method=modes.method)


def _transmissibility(system: System, modes: Modes, spec: dict, plan: Plan
                      ) -> dict[str, float]:
    """The transmissibility of each forcing at its frequency, or its largest over a band."""
    out = {}
    for forcing in system.forcing:
        if "band" in spec:
            lo, hi = spec["band"]
            grid = np.geomspace(lo, hi, spec["points"])
            checks = check_forcing(system, [dataclasses.replace(forcing, frequency_hz=float(f))
                                            for f in grid], modes=modes, plan=plan)
            out[forcing.name] = max(check.transmissibility for check in checks)
        else:
            (check,) = check_forcing(system, forcing, modes=modes, plan=plan)
            out[forcing.name] = check.transmissibility
    return out


def _static(system: System, plan: Plan) -> tuple[float, float | None, float]:
    """(largest translation m, largest load over rating, smallest margin to own max_deflection)."""
    rated = {iso.name: iso.rated_load for iso in system.isolators if iso.rated_load}
    limits = {iso.name: iso.max_deflection for iso in system.isolators if iso.max_deflection}
    deflection, ratio, own = 0.0, None, math.inf
    for case in solve_static(system, plan=plan):
        for iso in case.isolators:
            deflection = max(deflection, iso.translation)
            if iso.name in rated:
                r = abs(iso.axial_load) / rated[iso.name]
                ratio = r if ratio is None else max(ratio, r)
            if iso.name in limits:
                own = min(own, 1.0 - iso.translation / limits[iso.name])
    return deflection, ratio, own
