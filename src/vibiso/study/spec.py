"""The study file: what a design study varies, what it asks of each design, and how.

A study file is TOML (``docs/studies.md`` documents every key)::

    [variables]                          # parameters of the model file, with bounds
    beta = { lower = 0.0, upper = 30.0 } # the start is the model's value
    [objective]
    decouple = ["machine.y", "machine.rx"]

:func:`read_study` checks its structure (unknown keys, types: the schema
:mod:`vibiso.io.study_schema`), the :class:`Study` what its values mean together
(reversed bounds), and
:func:`check_study` checks it against a model (parameter names, starts inside their
bounds, DOF labels, isolator names): every mistake is a
:class:`~vibiso.errors.ModelError` naming the study file and the key.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..engine.modes import solve_modes
from ..errors import ModelError, VibisoError, did_you_mean
from ..io.catalogue import read_catalogue
from ..io.study_schema import (
    OBJECTIVE_TERMS,
    OPTIMISE_METHODS,
    SAMPLING_METHODS,
    ChoiceEntry,
    StudyFile,
    parse_study,
)
from ..io.toml_file import read_toml

if TYPE_CHECKING:
    from ..io.catalogue import Catalogue
    from ..model.system import System

__all__ = ["Study", "Variable", "CatalogueChoice", "Objective", "Constraints", "OptimiseOptions",
           "ToleranceSpec", "ParetoSpec", "read_study", "check_study", "OBJECTIVE_TERMS",
           "OPTIMISE_METHODS", "SAMPLING_METHODS"]

@dataclass(frozen=True)
class Variable:
    """A design variable: a parameter of the model file and its bounds.

    Attributes
    ----------
    name : str
    lower, upper : float
    start : float or None
        Where a local optimiser starts; None for the model's value.
    """

    name: str
    lower: float
    upper: float
    start: float | None = None

    def __post_init__(self) -> None:
        key = f"variables.{self.name}"
        if not self.lower < self.upper:
            raise ModelError(f"bounds reversed or empty: lower = {self.lower:g} must be below "
                             f"upper = {self.upper:g}", key=key)
        if self.start is not None and not self.lower <= self.start <= self.upper:
            raise ModelError(f"the start {self.start:g} is outside its bounds [{self.lower:g}, "
                             f"{self.upper:g}]; give a start inside them, or widen them",
                             key=f"{key}.start")


@dataclass(frozen=True)
class CatalogueChoice:
    """A choice of one catalogue part for a group of isolators (the same part for all).

    Attributes
    ----------
    name : str
    isolators : tuple of str
        Isolator names of the built system (``"I1"``, or ``"I1.upper"`` for one
        spring of a two-stage isolator).
    catalogue : Catalogue
    """

    name: str
    isolators: tuple[str, ...]
    catalogue: Catalogue


@dataclass(frozen=True)
class Objective:
    """What the optimiser minimises; every term given is weighted and summed.

    Attributes
    ----------
    decouple : tuple of str
        DOF labels: minimise ``1 - purity`` (mean over them) of the modes they dominate.
    frequencies : dict or None
        One of ``{"below": Hz}`` (minimise the highest elastic frequency over the
        limit), ``{"above": Hz}`` (the limit over the lowest) or ``{"clear": True}``
        (maximise the smallest distance, in log frequency, between a natural
        frequency and a ``[[forcing]]`` frequency).
    transmitted : dict or None
        ``{"at": "forcing"}``: the sum over the model's ``[[forcing]]`` of the
        transmissibility at its frequency; ``{"band": (lo, hi), "points": n}``: the
        largest transmissibility of each forcing's input over the band, summed.
    deflection : bool
        Minimise the largest static translation of any isolator (mm).
    weights : dict of str to float
        Per term; default 1.
    frame : str or (3, 3) list
        The frame of the decoupling's kinetic energy
        (:func:`vibiso.analysis.decoupling.frame_energy`): ``"global"``,
        ``"principal"``, ``"tra"`` or the rows of a user frame's axes.
    torque_axis : str or (3,) list or None
        The torque's direction, for ``frame = "tra"``.
    """

    decouple: tuple[str, ...] = ()
    frequencies: dict[str, Any] | None = None
    transmitted: dict[str, Any] | None = None
    deflection: bool = False
    weights: dict[str, float] = field(default_factory=dict)
    frame: Any = "global"
    torque_axis: Any = None

    def __post_init__(self) -> None:
        if self.frequencies is not None:
            if len(self.frequencies) != 1:
                raise ModelError("give one of below = Hz, above = Hz or clear = true",
                                 key="objective.frequencies")
            if self.frequencies.get("clear", True) is not True:
                raise ModelError("expected true", key="objective.frequencies.clear")
        band = (self.transmitted or {}).get("band")
        if band is not None and not band[1] > band[0]:
            raise ModelError(f"expected a number > {band[0]:g}, got {band[1]!r}",
                             key="objective.transmitted.band")

    @property
    def terms(self) -> tuple[str, ...]:
        """The terms given, in :data:`OBJECTIVE_TERMS` order."""
        given = {"decouple": bool(self.decouple), "frequencies": self.frequencies is not None,
                 "transmitted": self.transmitted is not None, "deflection": self.deflection}
        return tuple(name for name in OBJECTIVE_TERMS if given[name])


@dataclass(frozen=True)
class Constraints:
    """What every design must meet; each is reported as a margin, >= 0 when met.

    Attributes
    ----------
    rated_load : bool
        Every isolator with a ``rated_load`` carries at most it in every load case.
    max_deflection : float, bool or None
        Every isolator's static translation at most this (m); True for each
        isolator's own ``max_deflection``.
    min_hz, max_hz : float or None
        Every elastic natural frequency at least / at most this.
    clear_of_forcing : float or None
        Every natural frequency outside ``f_forcing * (1 -+ clear_of_forcing)``.
    min_purity : float or None
        Every mode dominated by an objective's ``decouple`` DOF at least this pure.
    """

    rated_load: bool = False
    max_deflection: float | bool | None = None
    min_hz: float | None = None
    max_hz: float | None = None
    clear_of_forcing: float | None = None
    min_purity: float | None = None

    def __post_init__(self) -> None:
        if self.min_purity is not None and self.min_purity > 1:
            raise ModelError("a purity is at most 1", key="constraints.min_purity")
        if self.min_hz is not None and self.max_hz is not None and self.min_hz >= self.max_hz:
            raise ModelError(f"bounds reversed: min_hz = {self.min_hz:g} must be below max_hz = "
                             f"{self.max_hz:g}", key="constraints.min_hz")

    @property
    def names(self) -> tuple[str, ...]:
        """The constraints given, in a fixed order."""
        out = []
        if self.rated_load:
            out.append("rated_load")
        if self.max_deflection not in (None, False):
            out.append("max_deflection")
        for name in ("min_hz", "max_hz", "clear_of_forcing", "min_purity"):
            if getattr(self, name) is not None:
                out.append(name)
        return tuple(out)


@dataclass(frozen=True)
class OptimiseOptions:
    """``[optimise]``: the method and its settings.

    Attributes
    ----------
    method : str
        One of :data:`OPTIMISE_METHODS`; default SLSQP, or differential_evolution
        when the study has catalogue choices.
    starts : int
        Local solves from the start and ``starts - 1`` further points (a scrambled
        Sobol sequence over the bounds, from ``seed``); the best is kept.
    seed : int
    maxiter : int
    tolerance : float
        The optimiser's ``ftol`` / ``tol``.
    gradients : str
        ``"auto"``: analytic where the study's terms have them
        (:mod:`vibiso.study.gradient`), else finite differences; ``"differences"``:
        always finite differences.
    """

    method: str | None = None
    starts: int = 1
    seed: int = 0
    maxiter: int = 200
    tolerance: float = 1e-12
    gradients: str = "auto"


@dataclass(frozen=True)
class ParetoSpec:
    """``[pareto]``: a front of two objective terms from repeated constrained solves.

    Attributes
    ----------
    objectives : (str, str)
        The first is minimised with the second bounded by each of ``points`` levels
        between its values at the two single-term optima.
    points : int
    """

    objectives: tuple[str, str]
    points: int = 5


@dataclass(frozen=True)
class ToleranceSpec:
    """``[tolerance]``: the scatter of a design and how it is sampled.

    Attributes
    ----------
    samples : int
    seed : int
    method : str
        One of :data:`SAMPLING_METHODS`.
    distribution : str
        ``"normal"`` (each ``cov``/``std`` is a standard deviation) or ``"uniform"``
        (each is the half-width).
    stiffness, mass : float
        Relative scatter of each isolator's stiffness and each body's mass and
        inertia (one factor per isolator, per body).
    cog, position : float
        Scatter of each body's CoG and each isolator's position (m, per axis).
    percentiles : tuple of float
    """

    samples: int = 256
    seed: int = 0
    method: str = "sobol"
    distribution: str = "normal"
    stiffness: float = 0.0
    mass: float = 0.0
    cog: float = 0.0
    position: float = 0.0
    percentiles: tuple[float, ...] = (5.0, 50.0, 95.0)

    def __post_init__(self) -> None:
        samples = self.samples
        if self.method == "sobol" and samples & (samples - 1):
            raise ModelError(f"a Sobol sequence takes a power of 2 samples (e.g. "
                             f"{1 << samples.bit_length()}), got {samples}; or use method = "
                             '"halton" or "random"', key="tolerance.samples")
        if max(self.percentiles) > 100:
            raise ModelError("a percentile is at most 100", key="tolerance.percentiles")


@dataclass(frozen=True)
class Study:
    """A design study as read from a study file.

    Attributes
    ----------
    variables : tuple of Variable
    choices : tuple of CatalogueChoice
    objective : Objective
    constraints : Constraints
    optimise : OptimiseOptions
    pareto : ParetoSpec or None
    sweep : dict of str to tuple of float
        The grid's values of each swept parameter (the grid is their product).
    tolerance : ToleranceSpec or None
    file : str or None
        The study file, for messages.
    """

    variables: tuple[Variable, ...] = ()
    choices: tuple[CatalogueChoice, ...] = ()
    objective: Objective = field(default_factory=Objective)
    constraints: Constraints = field(default_factory=Constraints)
    optimise: OptimiseOptions = field(default_factory=OptimiseOptions)
    pareto: ParetoSpec | None = None
    sweep: dict[str, tuple[float, ...]] = field(default_factory=dict)
    tolerance: ToleranceSpec | None = None
    file: str | None = None

    def __post_init__(self) -> None:
        if self.pareto is None:
            return
        if len(self.pareto.objectives) != 2:
            raise ModelError("expected two objective terms", key="pareto.objectives")
        terms = self.objective.terms
        for name in self.pareto.objectives:
            if name not in terms:
                raise ModelError(f'"{name}" is not a term of [objective] (it has '
                                 f"{', '.join(terms) or 'none'})", key="pareto.objectives")

    @property
    def variable_names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.variables)


# --------------------------------------------------------------------------- reading


def read_study(source: str | PathLike[str] | Mapping[str, Any], *,
               file: str | None = None) -> Study:
    """Read a study file (TOML) or the same content as a dict.

    The file is read by the one TOML reader (:func:`vibiso.io.toml_file.read_toml`)
    and checked against its schema (:mod:`vibiso.io.study_schema`); the
    :class:`Study` built from it checks what its values mean together.

    Parameters
    ----------
    source : path or mapping
    file : str, optional
        The file a mapping came from, for messages and for catalogue paths
        (relative to it; else to the working directory).

    Returns
    -------
    Study
        Checked for structure; :func:`check_study` checks it against a model.

    Raises
    ------
    ModelError
        Naming the study file and the key.
    """
    if isinstance(source, Mapping):
        data: Mapping[str, Any] = source
    else:
        data = read_toml(source, "study file")
        file = str(Path(source))
    parsed = parse_study(data, file)
    base = Path(file).parent if file else Path.cwd()
    try:
        return _study(parsed, base, file)
    except ModelError as err:
        raise err.located(file=file) from None


def _study(parsed: StudyFile, base: Path, file: str | None) -> Study:
    variables = tuple(Variable(str(name), v.lower, v.upper, v.start)
                      for name, v in parsed.variables.items())
    objective = parsed.objective
    frequencies = objective.frequencies
    transmitted: dict[str, Any] | None = None
    if objective.transmitted == "forcing":
        transmitted = {"at": "forcing"}
    elif objective.transmitted is not None:
        entry = objective.transmitted
        transmitted = {"band": (entry.band[0], entry.band[1]), "points": entry.points}
    sweep = {}
    for name, values in parsed.sweep.items():
        if isinstance(values, list):
            sweep[str(name)] = tuple(values)
            continue
        start, stop, num = values.start, values.stop, values.num
        step = (stop - start) / (num - 1) if num > 1 else 0.0
        sweep[str(name)] = tuple(start + k * step for k in range(num - 1)) + (
            (stop,) if num > 1 else (start,))
    tolerance = parsed.tolerance
    return Study(
        variables=variables,
        choices=tuple(_choice(n, entry, base, file) for n, entry in enumerate(parsed.choices)),
        objective=Objective(
            decouple=objective.decouple,
            frequencies=None if frequencies is None else frequencies.model_dump(
                exclude_none=True),
            transmitted=transmitted, deflection=objective.deflection,
            weights=objective.weights.model_dump(exclude_none=True), frame=objective.frame,
            torque_axis=objective.torque_axis),
        constraints=Constraints(**parsed.constraints.model_dump()),
        optimise=OptimiseOptions(**parsed.optimise.model_dump()),
        pareto=None if parsed.pareto is None else ParetoSpec(
            parsed.pareto.objectives, parsed.pareto.points),  # type: ignore[arg-type]
        sweep=sweep,
        tolerance=None if tolerance is None else ToleranceSpec(
            samples=tolerance.samples, seed=tolerance.seed, method=tolerance.method,
            distribution=tolerance.distribution,
            percentiles=tuple(tolerance.percentiles),
            **{name: getattr(tolerance, name).model_dump()[unit]
               for name, unit in _SCATTER if getattr(tolerance, name) is not None}),
        file=file)


#: ``[tolerance]``'s scatter keys and the unit key of each.
_SCATTER = (("stiffness", "cov"), ("mass", "cov"), ("cog", "std"), ("position", "std"))


def _choice(n: int, entry: ChoiceEntry, base: Path, file: str | None) -> CatalogueChoice:
    try:
        catalogue = read_catalogue(base / entry.catalogue)
    except ModelError as err:  # in the catalogue file: that file, then what is wrong there
        raise ModelError(f"{err.file}: {err.message}", file=file,
                         key=f"choices[{n}].catalogue") from None
    if entry.parts is not None:
        catalogue = catalogue.subset(entry.parts, key=f"choices[{n}].parts", file=file)
    name = f"choice {n + 1}" if entry.name is None else entry.name
    return CatalogueChoice(name, entry.isolators, catalogue)


# --------------------------------------------------------------------------- against a model


def check_study(study: Study, parameters: Mapping[str, float], system: System) -> None:
    """Check a study against the model it is run on.

    Parameters
    ----------
    study : Study
    parameters : mapping of str to float
        The model's parameters and their values.
    system : System
        The model as built from them.

    Raises
    ------
    ModelError
        An unknown parameter, a start outside its bounds, an unknown DOF label or
        isolator name, naming the study file and the key.
    """
    known = tuple(parameters)

    def unknown(key: str, name: str) -> ModelError:
        listed = ", ".join(known) if known else "none (the model file has no [parameters])"
        return ModelError(f'unknown parameter "{name}"{did_you_mean(name, known)}; the '
                          f"model's parameters are {listed}", file=study.file, key=key)

    for v in study.variables:
        if v.name not in parameters:
            raise unknown(f"variables.{v.name}", v.name)
        start = parameters[v.name] if v.start is None else v.start
        if not v.lower <= start <= v.upper:
            raise ModelError(f"the start {start:g} (the model's value) is outside its bounds "
                             f"[{v.lower:g}, {v.upper:g}]; give a start inside them "
                             "(start = ...) or widen them", file=study.file,
                             key=f"variables.{v.name}")
    for name in study.sweep:
        if name not in parameters:
            raise unknown(f"sweep.{name}", name)
    labels = system.dof_labels
    for label in study.objective.decouple:
        if label not in labels:
            raise ModelError(f'unknown DOF "{label}"{did_you_mean(label, labels)}; DOFs are '
                             'written body.x ... body.rz, e.g. "' + labels[0] + '"',
                             file=study.file, key="objective.decouple")
    if study.objective.decouple:
        from ..analysis.decoupling import purity

        try:
            purity(system, solve_modes(system), study.objective.decouple,
                   frame=study.objective.frame, torque_axis=study.objective.torque_axis)
        except VibisoError as err:
            raise ModelError(str(err), file=study.file, key="objective.frame") from None
    if study.constraints.min_purity is not None and not study.objective.decouple:
        raise ModelError("min_purity needs the DOFs of [objective] decouple", file=study.file,
                         key="constraints.min_purity")
    names = tuple(iso.name for iso in system.isolators)
    for n, choice in enumerate(study.choices):
        for iso in choice.isolators:
            if iso not in names:
                raise ModelError(f'unknown isolator "{iso}"{did_you_mean(iso, names)}; the '
                                 f"isolators are {', '.join(names)}", file=study.file,
                                 key=f"choices[{n}].isolators")
    needs_forcing = (study.objective.transmitted is not None
                     or study.constraints.clear_of_forcing is not None
                     or (study.objective.frequencies or {}).get("clear"))
    if needs_forcing and not system.forcing:
        raise ModelError("the objective or a constraint uses the forcing frequencies, but the "
                         "model file has no [[forcing]]", file=study.file,
                         key="objective" if study.objective.transmitted else "constraints")
