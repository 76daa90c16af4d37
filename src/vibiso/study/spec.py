"""The study file: what a design study varies, what it asks of each design, and how.

A study file is TOML (``docs/studies.md`` documents every key)::

    [variables]                          # parameters of the model file, with bounds
    beta = { lower = 0.0, upper = 30.0 } # the start is the model's value
    [objective]
    decouple = ["machine.y", "machine.rx"]

:func:`read_study` checks its structure (unknown keys, types, reversed bounds) and
:func:`check_study` checks it against a model (parameter names, starts inside their
bounds, DOF labels, isolator names): every mistake is a
:class:`~vibiso.errors.ModelError` naming the study file and the key.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..engine.modes import solve_modes
from ..errors import ModelError, VibisoError, did_you_mean

if TYPE_CHECKING:
    from ..model.system import System
    from .catalogue import Catalogue

__all__ = ["Study", "Variable", "CatalogueChoice", "Objective", "Constraints", "OptimiseOptions",
           "ToleranceSpec", "ParetoSpec", "read_study", "check_study", "OBJECTIVE_TERMS",
           "OPTIMISE_METHODS", "SAMPLING_METHODS"]

#: The objective's terms, each minimised (a weighted sum when there are several).
OBJECTIVE_TERMS = ("decouple", "frequencies", "transmitted", "deflection")
#: ``[optimise] method``: scipy.optimize's local methods and its global search.
OPTIMISE_METHODS = ("SLSQP", "trust-constr", "differential_evolution")
#: ``[tolerance] method``: scrambled Sobol or Halton points (scipy.stats.qmc) or plain
#: pseudo-random Monte Carlo.
SAMPLING_METHODS = ("sobol", "halton", "random")
_DISTRIBUTIONS = ("normal", "uniform")
_TOP_KEYS = ("variables", "choices", "objective", "constraints", "optimise", "pareto", "sweep",
             "tolerance")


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

    @property
    def variable_names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.variables)


# --------------------------------------------------------------------------- reading


class _Reader:
    """Checks one study file's values, each error naming the file and the key."""

    def __init__(self, file: str | None, base: Path) -> None:
        self.file = file
        self.base = base

    def error(self, key: str, message: str) -> ModelError:
        return ModelError(message, file=self.file, key=key)

    def table(self, value: object, key: str) -> Mapping[str, Any]:
        if not isinstance(value, Mapping):
            raise self.error(key, f"expected a table (key = value pairs), got {value!r}")
        return value

    def keys(self, value: Mapping[str, Any], key: str | None, allowed: Sequence[str]) -> None:
        for name in value:
            if name not in allowed:
                where = f"{key}.{name}" if key else str(name)
                raise self.error(where, f"unknown key{did_you_mean(str(name), allowed)}; "
                                 f"allowed keys: {', '.join(allowed)}")

    def number(self, value: object, key: str, *, minimum: float | None = None,
               above: float | None = None) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(key, f"expected a number, got {value!r}")
        number = float(value)
        if not math.isfinite(number):
            raise self.error(key, f"expected a finite number, got {value!r}")
        if minimum is not None and number < minimum:
            raise self.error(key, f"expected a number >= {minimum:g}, got {value!r}")
        if above is not None and number <= above:
            raise self.error(key, f"expected a number > {above:g}, got {value!r}")
        return number

    def whole(self, value: object, key: str, minimum: int = 1) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            raise self.error(key, f"expected a whole number >= {minimum}, got {value!r}")
        return int(value)

    def labels(self, value: object, key: str) -> tuple[str, ...]:
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list) or not value or not all(
                isinstance(v, str) and v for v in value):
            raise self.error(key, f'expected a list of names such as ["machine.y"], got {value!r}')
        return tuple(value)

    def choice(self, value: object, key: str, allowed: Sequence[str]) -> str:
        if value not in allowed:
            hint = did_you_mean(value, allowed) if isinstance(value, str) else ""
            raise self.error(key, f"expected one of {', '.join(allowed)}, got {value!r}{hint}")
        return str(value)


def read_study(source: str | PathLike[str] | Mapping[str, Any], *,
               file: str | None = None) -> Study:
    """Read a study file (TOML) or the same content as a dict.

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
        if not isinstance(source, (str, PathLike)):
            raise ModelError(f"expected the path of a study file or its content as a dict, got "
                             f"{type(source).__name__}")
        path = Path(source)
        file = str(path)
        try:
            text = path.read_text(encoding="utf-8-sig")
        except (OSError, UnicodeDecodeError) as err:
            raise ModelError(f"cannot read the study file: {getattr(err, 'strerror', None) or err}",
                             file=file) from None
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as err:
            raise ModelError(f"TOML syntax error: {err}", file=file) from None
    base = Path(file).parent if file else Path.cwd()
    r = _Reader(file, base)
    r.keys(data, None, _TOP_KEYS)
    variables = _variables(r, data.get("variables", {}))
    choices = _choices(r, data.get("choices", []))
    objective = _objective(r, data.get("objective", {}))
    constraints = _constraints(r, data.get("constraints", {}))
    optimise = _optimise(r, data.get("optimise", {}))
    pareto = _pareto(r, data["pareto"], objective) if "pareto" in data else None
    sweep = _sweep(r, data.get("sweep", {}))
    tolerance = _tolerance(r, data["tolerance"]) if "tolerance" in data else None
    return Study(variables=variables, choices=choices, objective=objective,
                 constraints=constraints, optimise=optimise, pareto=pareto, sweep=sweep,
                 tolerance=tolerance, file=file)


def _variables(r: _Reader, value: object) -> tuple[Variable, ...]:
    out = []
    for name, entry in r.table(value, "variables").items():
        key = f"variables.{name}"
        entry = r.table(entry, key)
        r.keys(entry, key, ("lower", "upper", "start"))
        for bound in ("lower", "upper"):
            if bound not in entry:
                raise r.error(f"{key}.{bound}", "missing: a variable needs lower and upper bounds")
        lower = r.number(entry["lower"], f"{key}.lower")
        upper = r.number(entry["upper"], f"{key}.upper")
        if not lower < upper:
            raise r.error(key, f"bounds reversed or empty: lower = {lower:g} must be below "
                          f"upper = {upper:g}")
        start = None
        if "start" in entry:
            start = r.number(entry["start"], f"{key}.start")
            _inside(r, key + ".start", start, lower, upper)
        out.append(Variable(str(name), lower, upper, start))
    return tuple(out)


def _inside(r: _Reader, key: str, start: float, lower: float, upper: float) -> None:
    if not lower <= start <= upper:
        raise r.error(key, f"the start {start:g} is outside its bounds [{lower:g}, {upper:g}]; "
                      "give a start inside them, or widen them")


def _choices(r: _Reader, value: object) -> tuple[CatalogueChoice, ...]:
    from .catalogue import read_catalogue

    if not isinstance(value, list):
        raise r.error("choices", "expected an array of tables ([[choices]])")
    out = []
    for n, entry in enumerate(value):
        key = f"choices[{n}]"
        entry = r.table(entry, key)
        r.keys(entry, key, ("name", "isolators", "catalogue", "parts"))
        for needed in ("isolators", "catalogue"):
            if needed not in entry:
                raise r.error(f"{key}.{needed}", "missing: a choice names its isolators and "
                              "its catalogue file")
        isolators = r.labels(entry["isolators"], f"{key}.isolators")
        if not isinstance(entry["catalogue"], str):
            raise r.error(f"{key}.catalogue", "expected the path of a catalogue CSV file")
        catalogue = read_catalogue(r.base / entry["catalogue"])
        if "parts" in entry:
            parts = r.labels(entry["parts"], f"{key}.parts")
            catalogue = catalogue.subset(parts, key=f"{key}.parts", file=r.file)
        name = entry.get("name", f"choice {n + 1}")
        if not isinstance(name, str):
            raise r.error(f"{key}.name", f"expected a name, got {name!r}")
        out.append(CatalogueChoice(name, isolators, catalogue))
    return tuple(out)


def _objective(r: _Reader, value: object) -> Objective:
    value = r.table(value, "objective")
    r.keys(value, "objective", (*OBJECTIVE_TERMS, "weights", "frame", "torque_axis"))
    decouple = r.labels(value["decouple"], "objective.decouple") if "decouple" in value else ()
    frequencies = None
    if "frequencies" in value:
        entry = r.table(value["frequencies"], "objective.frequencies")
        r.keys(entry, "objective.frequencies", ("below", "above", "clear"))
        if len(entry) != 1:
            raise r.error("objective.frequencies", "give one of below = Hz, above = Hz or "
                          "clear = true")
        (kind, limit), = entry.items()
        if kind == "clear":
            if limit is not True:
                raise r.error("objective.frequencies.clear", "expected true")
            frequencies = {"clear": True}
        else:
            frequencies = {kind: r.number(limit, f"objective.frequencies.{kind}", above=0.0)}
    transmitted = None
    if "transmitted" in value:
        entry = value["transmitted"]
        if entry == "forcing":
            transmitted = {"at": "forcing"}
        else:
            entry = r.table(entry, "objective.transmitted")
            r.keys(entry, "objective.transmitted", ("band", "points"))
            band = entry.get("band")
            if not (isinstance(band, list) and len(band) == 2):
                raise r.error("objective.transmitted.band", 'expected [low, high] in Hz (or '
                              'transmitted = "forcing")')
            lo = r.number(band[0], "objective.transmitted.band", above=0.0)
            hi = r.number(band[1], "objective.transmitted.band", above=lo)
            points = r.whole(entry.get("points", 50), "objective.transmitted.points", 2)
            transmitted = {"band": (lo, hi), "points": points}
    deflection = value.get("deflection", False)
    if not isinstance(deflection, bool):
        raise r.error("objective.deflection", f"expected true or false, got {deflection!r}")
    weights = {}
    for name, w in r.table(value.get("weights", {}), "objective.weights").items():
        if name not in OBJECTIVE_TERMS:
            raise r.error(f"objective.weights.{name}", f"unknown term"
                          f"{did_you_mean(name, OBJECTIVE_TERMS)}; the terms are "
                          f"{', '.join(OBJECTIVE_TERMS)}")
        weights[name] = r.number(w, f"objective.weights.{name}", minimum=0.0)
    frame = value.get("frame", "global")
    if not isinstance(frame, (str, list)):
        raise r.error("objective.frame", 'expected "global", "principal", "tra" or a frame\'s '
                      f"axes (three rows), got {frame!r}")
    torque = value.get("torque_axis")
    if torque is not None and not isinstance(torque, (str, list)):
        raise r.error("objective.torque_axis", f'expected "x", "y", "z" or a direction, got '
                      f"{torque!r}")
    return Objective(decouple, frequencies, transmitted, deflection, weights, frame, torque)


def _constraints(r: _Reader, value: object) -> Constraints:
    value = r.table(value, "constraints")
    allowed = ("rated_load", "max_deflection", "min_hz", "max_hz", "clear_of_forcing",
               "min_purity")
    r.keys(value, "constraints", allowed)
    rated = value.get("rated_load", False)
    if not isinstance(rated, bool):
        raise r.error("constraints.rated_load", f"expected true or false, got {rated!r}")
    deflection = value.get("max_deflection")
    if deflection is not None and not isinstance(deflection, bool):
        deflection = r.number(deflection, "constraints.max_deflection", above=0.0)
    out = {name: r.number(value[name], f"constraints.{name}", above=0.0)
           for name in ("min_hz", "max_hz", "clear_of_forcing", "min_purity") if name in value}
    if "min_purity" in out and out["min_purity"] > 1:
        raise r.error("constraints.min_purity", "a purity is at most 1")
    if "min_hz" in out and "max_hz" in out and out["min_hz"] >= out["max_hz"]:
        raise r.error("constraints.min_hz", f"bounds reversed: min_hz = {out['min_hz']:g} must "
                      f"be below max_hz = {out['max_hz']:g}")
    return Constraints(rated_load=rated, max_deflection=deflection, **out)


def _optimise(r: _Reader, value: object) -> OptimiseOptions:
    value = r.table(value, "optimise")
    r.keys(value, "optimise", ("method", "starts", "seed", "maxiter", "tolerance", "gradients"))
    method = (r.choice(value["method"], "optimise.method", OPTIMISE_METHODS)
              if "method" in value else None)
    return OptimiseOptions(
        method=method, starts=r.whole(value.get("starts", 1), "optimise.starts"),
        seed=r.whole(value.get("seed", 0), "optimise.seed", 0),
        maxiter=r.whole(value.get("maxiter", 200), "optimise.maxiter"),
        tolerance=r.number(value.get("tolerance", 1e-12), "optimise.tolerance", above=0.0),
        gradients=r.choice(value.get("gradients", "auto"), "optimise.gradients",
                           ("auto", "differences")))


def _pareto(r: _Reader, value: object, objective: Objective) -> ParetoSpec:
    value = r.table(value, "pareto")
    r.keys(value, "pareto", ("objectives", "points"))
    names = r.labels(value.get("objectives"), "pareto.objectives")
    if len(names) != 2:
        raise r.error("pareto.objectives", "expected two objective terms")
    for name in names:
        if name not in objective.terms:
            raise r.error("pareto.objectives", f'"{name}" is not a term of [objective] (it has '
                          f"{', '.join(objective.terms) or 'none'})")
    return ParetoSpec((names[0], names[1]), r.whole(value.get("points", 5), "pareto.points", 2))


def _sweep(r: _Reader, value: object) -> dict[str, tuple[float, ...]]:
    out = {}
    for name, entry in r.table(value, "sweep").items():
        key = f"sweep.{name}"
        if isinstance(entry, list):
            values = tuple(r.number(v, key) for v in entry)
            if not values:
                raise r.error(key, "expected at least one value")
        else:
            entry = r.table(entry, key)
            r.keys(entry, key, ("start", "stop", "num"))
            for needed in ("start", "stop", "num"):
                if needed not in entry:
                    raise r.error(f"{key}.{needed}", "missing: a range is start, stop, num")
            start, stop = r.number(entry["start"], f"{key}.start"), r.number(entry["stop"],
                                                                             f"{key}.stop")
            num = r.whole(entry["num"], f"{key}.num")
            step = (stop - start) / (num - 1) if num > 1 else 0.0
            values = tuple(start + k * step for k in range(num - 1)) + (
                (stop,) if num > 1 else (start,))
        out[str(name)] = values
    return out


def _tolerance(r: _Reader, value: object) -> ToleranceSpec:
    value = r.table(value, "tolerance")
    r.keys(value, "tolerance", ("samples", "seed", "method", "distribution", "stiffness",
                                "mass", "cog", "position", "percentiles"))
    scatter = {}
    for name, unit in (("stiffness", "cov"), ("mass", "cov"), ("cog", "std"),
                       ("position", "std")):
        if name in value:
            entry = r.table(value[name], f"tolerance.{name}")
            r.keys(entry, f"tolerance.{name}", (unit,))
            if unit not in entry:
                raise r.error(f"tolerance.{name}.{unit}", "missing")
            scatter[name] = r.number(entry[unit], f"tolerance.{name}.{unit}", minimum=0.0)
    method = r.choice(value.get("method", "sobol"), "tolerance.method", SAMPLING_METHODS)
    samples = r.whole(value.get("samples", 256), "tolerance.samples", 2)
    if method == "sobol" and samples & (samples - 1):
        raise r.error("tolerance.samples", f"a Sobol sequence takes a power of 2 samples "
                      f"(e.g. {1 << samples.bit_length()}), got {samples}; or use method = "
                      '"halton" or "random"')
    percentiles = value.get("percentiles", [5.0, 50.0, 95.0])
    if not isinstance(percentiles, list) or not percentiles:
        raise r.error("tolerance.percentiles", "expected a list of percentiles, 0 to 100")
    ps = tuple(r.number(p, "tolerance.percentiles", minimum=0.0) for p in percentiles)
    if max(ps) > 100:
        raise r.error("tolerance.percentiles", "a percentile is at most 100")
    return ToleranceSpec(
        samples=samples, seed=r.whole(value.get("seed", 0), "tolerance.seed", 0), method=method,
        distribution=r.choice(value.get("distribution", "normal"), "tolerance.distribution",
                              _DISTRIBUTIONS), percentiles=ps, **scatter)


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
