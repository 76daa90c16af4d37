"""Optimise a design: parameters within bounds and catalogue parts for groups of isolators.

Continuous problems go to a local method of :func:`scipy.optimize.minimize`
(SLSQP or trust-constr) in variables scaled to [0, 1], from the start and from
further starting points of a seeded Sobol sequence; the local solves are independent
and run on the study's :class:`~vibiso.study.runner.Runner`. A study with catalogue
choices, or ``method = "differential_evolution"``, is searched globally by
:func:`scipy.optimize.differential_evolution` with a seed (a catalogue choice is an
integer variable), each generation's designs evaluated together on the runner.
Constraints are margins >= 0 (:class:`~vibiso.study.evaluate.Evaluation`).

The optimum is the best design evaluated that meets every constraint exactly (the
start included), so it is never worse than the start and every constraint holds at
it; with no such design it is the one nearest to meeting them.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import partial
from os import PathLike
from pathlib import Path

import numpy as np
import scipy.optimize
from numpy.typing import NDArray

from ..errors import AnalysisError
from .evaluate import DesignModel, Evaluation, evaluate
from .gradient import analytic_gradients, gradients
from .runner import Runner
from .spec import OptimiseOptions, Study, check_study

__all__ = ["OptimisationResult", "LocalSolve", "optimise", "FAILED_OBJECTIVE"]

#: The objective given to the optimiser for a design that failed to evaluate.
FAILED_OBJECTIVE = 1e10


@dataclass(frozen=True)
class _Goal:
    """What one solve minimises: weighted terms, optionally with one term bounded above."""

    weights: tuple[tuple[str, float], ...] | None = None
    bound: tuple[str, float] | None = None

    def score(self, e: Evaluation) -> float:
        if not e.ok or not math.isfinite(e.objective):
            return FAILED_OBJECTIVE
        if self.weights is None:
            return e.objective
        return float(sum(w * e.terms[t] for t, w in self.weights))

    def margins(self, e: Evaluation, names: tuple[str, ...]) -> list[float]:
        out = [e.constraints.get(n, -1.0) if e.ok else -1.0 for n in names]
        if self.bound is not None:
            term, level = self.bound
            out.append(level - e.terms[term] if e.ok else -1.0)
        return out

    def score_gradient(self, terms: Mapping[str, NDArray[np.float64]],
                       objective_weights: Mapping[str, float]) -> NDArray[np.float64]:
        pairs = self.weights if self.weights is not None else tuple(
            (t, objective_weights.get(t, 1.0)) for t in terms)
        return sum((w * terms[t] for t, w in pairs), np.zeros(len(next(iter(terms.values())))))

    def margin_gradients(self, terms: Mapping[str, NDArray[np.float64]],
                         jac: NDArray[np.float64]) -> NDArray[np.float64]:
        if self.bound is None:
            return jac
        return np.vstack([jac, -terms[self.bound[0]][None, :]])

    def feasible(self, e: Evaluation, names: tuple[str, ...]) -> bool:
        return e.ok and all(m >= 0 for m in self.margins(e, names))


@dataclass(frozen=True, eq=False)
class LocalSolve:
    """One solve of an optimisation (one starting point, or the global search).

    Attributes
    ----------
    start : dict of str to float
    best : Evaluation
        The best design it evaluated (feasible where one was).
    history : tuple of Evaluation
        Every design it evaluated, in order.
    success : bool
    message : str
        The optimiser's.
    """

    start: dict[str, float]
    best: Evaluation
    history: tuple[Evaluation, ...]
    success: bool
    message: str


@dataclass(frozen=True, eq=False)
class OptimisationResult:
    """An optimised design, the start it came from, and how it got there.

    Attributes
    ----------
    parameters : dict of str to float
        The optimum value of each variable.
    parts : dict of str to str
        The part chosen for each catalogue choice.
    start : Evaluation
        The model as given (each choice's first part).
    best : Evaluation
        The optimum.
    solves : tuple of LocalSolve
        One per starting point (or the global search).
    pareto : tuple of Evaluation
        The Pareto front of ``[pareto]``, first term ascending; empty without one.
    method : str
        The scipy method, and where the solves ran.
    constraint_names : tuple of str
    pareto_terms : tuple of str
        The two terms of the Pareto front.
    """

    parameters: dict[str, float]
    parts: dict[str, str]
    start: Evaluation
    best: Evaluation
    solves: tuple[LocalSolve, ...]
    pareto: tuple[Evaluation, ...] = ()
    method: str = ""
    constraint_names: tuple[str, ...] = field(default=())
    pareto_terms: tuple[str, ...] = field(default=())

    @property
    def history(self) -> tuple[Evaluation, ...]:
        """Every design evaluated, solve after solve."""
        return tuple(e for s in self.solves for e in s.history)

    @property
    def evaluations(self) -> int:
        """How many designs were evaluated."""
        return len(self.history)

    @property
    def convergence(self) -> NDArray[np.float64]:
        """``(nevaluations,)`` the best feasible objective so far (nan before the first)."""
        best, out = math.inf, []
        for e in self.history:
            if e.feasible and e.objective < best:
                best = e.objective
            out.append(best if math.isfinite(best) else math.nan)
        return np.array(out)

    def to_dict(self) -> dict:
        """JSON-ready: ``parameters``, ``objective`` and ``constraints`` before and after."""
        return {
            "parameters": dict(self.parameters), "parts": dict(self.parts),
            "objective": {"start": self.start.objective, "optimum": self.best.objective},
            "terms": {name: {"start": self.start.terms.get(name),
                             "optimum": self.best.terms.get(name)} for name in self.best.terms},
            "constraints": {name: {"start": self.start.constraints.get(name),
                                   "optimum": self.best.constraints.get(name),
                                   "holds": self.best.constraints.get(name, -1.0) >= 0}
                            for name in self.constraint_names},
            "purity": {"start": self.start.purity, "optimum": self.best.purity},
            "frequencies_hz": {"start": self.start.frequencies_hz.tolist(),
                               "optimum": self.best.frequencies_hz.tolist()},
            "feasible": self.best.feasible, "evaluations": self.evaluations,
            "method": self.method,
            "solves": [{"start": s.start, "objective": s.best.objective, "success": s.success,
                        "message": s.message, "evaluations": len(s.history)}
                       for s in self.solves],
            "convergence": self.convergence.tolist(),
            "pareto": [{"values": e.values, "terms": e.terms} for e in self.pareto],
        }

    def write(self, model: DesignModel, path: str | PathLike[str], study: Study | None = None
              ) -> Path:
        """Write the optimised model file to ``path``: its parameters at the optimum and,
        with catalogue choices, the chosen parts in their isolators.

        Parameters
        ----------
        model : DesignModel
            One that writes itself (``model.write(path, values)``), as
            :class:`vibiso.ParametrisedModel` does.
        path : path
        study : Study, optional
            The study, needed when it chose catalogue parts.

        Returns
        -------
        Path
        """
        writer = getattr(model, "write", None)
        if writer is None:
            raise AnalysisError(f"{type(model).__name__} cannot write a model file")
        values = {**model.parameters, **self.parameters}
        if not self.parts:
            writer(path, values)
            return Path(path)
        from ..io.parametrised import ParametrisedModel
        from .catalogue import part_entry

        if study is None or not isinstance(model, ParametrisedModel):
            raise AnalysisError("writing the chosen catalogue parts needs the study and a "
                                "ParametrisedModel")

        data = model.filled(values)
        chosen = {}
        for choice in study.choices:
            part = choice.catalogue.part(self.parts[choice.name])
            chosen.update(dict.fromkeys(choice.isolators, part))
        for entry in data.get("isolators", []):
            name = entry["name"]
            for key, prefix in ((name, ""), (f"{name}.upper", ""), (f"{name}.lower", "lower_")):
                if key in chosen:
                    part_entry(entry, chosen[key], prefix)
        filled = dataclasses.replace(model, parameters={}, sites=(), data=data)
        filled.write(path)
        return Path(path)


class _Problem:
    """The study as a function of the unit-scaled variables (and part indices)."""

    def __init__(self, model: DesignModel, study: Study, goal: _Goal) -> None:
        self.model, self.study, self.goal = model, study, goal
        self.names = study.variable_names
        self.lower = np.array([v.lower for v in study.variables])
        self.span = np.array([v.upper - v.lower for v in study.variables])
        self.constraints = study.constraints.names
        self.cache: dict[tuple[float, ...], Evaluation] = {}
        self.history: list[Evaluation] = []
        self.analytic = (analytic_gradients(study) and hasattr(model, "tangent")
                         and bool(self.names))
        self.derivatives: dict[tuple[float, ...], tuple | None] = {}

    def design(self, x: NDArray[np.float64]) -> tuple[dict[str, float], dict[str, str]]:
        n = len(self.names)
        u = np.clip(x[:n], 0.0, 1.0)
        values = dict(zip(self.names, (self.lower + u * self.span).tolist()))
        parts = {c.name: c.catalogue.parts[round(float(x[n + k]))].part
                 for k, c in enumerate(self.study.choices)}
        return values, parts

    def evaluation(self, x: NDArray[np.float64]) -> Evaluation:
        key = tuple(float(v) for v in x)
        if key not in self.cache:
            values, parts = self.design(np.asarray(x, dtype=float))
            e = evaluate(self.model, self.study, values, parts)
            self.cache[key] = e
            self.history.append(e)
        return self.cache[key]

    def objective(self, x: NDArray[np.float64]) -> float:
        return self.goal.score(self.evaluation(x))

    def margins(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.array(self.goal.margins(self.evaluation(x), self.constraints), dtype=float)

    def best(self) -> Evaluation:
        return _best(self.history, self.goal, self.constraints)

    def _derivatives(self, x: NDArray[np.float64]) -> tuple | None:
        key = tuple(float(v) for v in x)
        if key not in self.derivatives:
            e = self.evaluation(x)
            found = gradients(self.model, self.study, e, self.constraints)
            if found is not None:
                terms, jac = found
                self.derivatives[key] = (
                    self.goal.score_gradient(terms, self.study.objective.weights) * self.span,
                    self.goal.margin_gradients(terms, jac) * self.span[None, :])
            else:
                self.derivatives[key] = None
        return self.derivatives[key]

    def objective_gradient(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        found = self._derivatives(x)
        if found is None:   # repeated modes here: difference the evaluations instead
            return scipy.optimize.approx_fprime(x, self.objective, 1.49e-8)
        return found[0]

    def margin_jacobian(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        found = self._derivatives(x)
        if found is None:
            return scipy.optimize.approx_fprime(x, self.margins, 1.49e-8)
        return found[1]


def _best(history: list[Evaluation] | tuple[Evaluation, ...], goal: _Goal,
          names: tuple[str, ...]) -> Evaluation:
    """The lowest-scoring feasible design, else the least infeasible one (first of equals)."""
    feasible = [e for e in history if goal.feasible(e, names)]
    if feasible:
        return min(feasible, key=goal.score)
    return min(history, key=lambda e: (sum(min(m, 0.0) for m in goal.margins(e, names)) * -1,
                                       goal.score(e)))


def _local(model: DesignModel, study: Study, goal: _Goal, method: str,
           x0: tuple[float, ...]) -> LocalSolve:
    """One local solve from ``x0`` (unit-scaled), as a task for the runner."""
    problem = _Problem(model, study, goal)
    x_start = np.array(x0, dtype=float)
    problem.evaluation(x_start)
    ncon = len(problem.constraints) + (goal.bound is not None)
    options = study.optimise
    with warnings.catch_warnings():
        # trust-constr's quasi-Newton update warns when a step leaves the gradient unchanged
        # (at convergence); that is not the user's to act on.
        warnings.filterwarnings("ignore", category=UserWarning, module=r"scipy\.optimize")
        result = _minimise(problem, method, x_start, ncon, options)
    problem.evaluation(np.clip(result.x, 0.0, 1.0))
    start = problem.design(x_start)[0]
    return LocalSolve(start=start, best=problem.best(), history=tuple(problem.history),
                      success=bool(result.success), message=str(result.message))


def _minimise(problem: _Problem, method: str, x0: NDArray[np.float64], ncon: int,
              options: OptimiseOptions) -> scipy.optimize.OptimizeResult:
    n = len(x0)
    jac = problem.objective_gradient if problem.analytic else None
    cjac = problem.margin_jacobian if problem.analytic else None
    if method == "SLSQP":
        constraints = ([{"type": "ineq", "fun": problem.margins, **(
            {"jac": cjac} if cjac else {})}] if ncon else [])
        result = scipy.optimize.minimize(
            problem.objective, x0, method="SLSQP", jac=jac, bounds=[(0.0, 1.0)] * n,
            constraints=constraints,
            options={"maxiter": options.maxiter, "ftol": options.tolerance})
    else:
        constraints = ([scipy.optimize.NonlinearConstraint(
            problem.margins, 0.0, np.inf, **({"jac": cjac} if cjac else {}))] if ncon else [])
        result = scipy.optimize.minimize(
            problem.objective, x0, method="trust-constr", jac=jac,
            bounds=scipy.optimize.Bounds(np.zeros(n), np.ones(n)), constraints=constraints,
            options={"maxiter": options.maxiter, "gtol": options.tolerance,
                     "xtol": options.tolerance})
    return result


def _global(model: DesignModel, study: Study, goal: _Goal, x0: tuple[float, ...],
            runner: Runner) -> LocalSolve:
    """The seeded global search, catalogue choices as integers; each generation's designs
    are evaluated together on the runner (``updating="deferred"``, whichever runner, so
    that the search is the same in-process and on a cluster)."""
    problem = _Problem(model, study, goal)
    x_start = np.array(x0, dtype=float)
    problem.evaluation(x_start)
    n = len(study.variables)
    bounds = [(0.0, 1.0)] * n + [(0.0, len(c.catalogue) - 1.0) for c in study.choices]
    integrality = [False] * n + [True] * len(study.choices)
    ncon = len(problem.constraints) + (goal.bound is not None)
    constraints = ([scipy.optimize.NonlinearConstraint(problem.margins, 0.0, np.inf)]
                   if ncon else ())
    options = study.optimise

    def generation(func: Callable, population) -> list[float]:
        todo = [np.asarray(x, dtype=float) for x in population]
        fresh = [x for x in todo if tuple(float(v) for v in x) not in problem.cache]
        designs = [problem.design(x) for x in fresh]
        done = runner.map(partial(_design, model, study), designs,
                          on_error=_failed_design)
        for x, e in zip(fresh, done):
            problem.cache[tuple(float(v) for v in x)] = e
            problem.history.append(e)
        return [problem.objective(x) for x in todo]

    result = scipy.optimize.differential_evolution(
        problem.objective, bounds, seed=np.random.default_rng(options.seed),
        maxiter=options.maxiter, tol=max(options.tolerance, 1e-8), constraints=constraints,
        integrality=integrality, x0=x_start, polish=False, updating="deferred", workers=generation)
    problem.evaluation(np.asarray(result.x, dtype=float))
    return LocalSolve(start=problem.design(x_start)[0], best=problem.best(),
                      history=tuple(problem.history), success=bool(result.success),
                      message=str(result.message))


def _design(model: DesignModel, study: Study,
            design: tuple[dict[str, float], dict[str, str]]) -> Evaluation:
    return evaluate(model, study, design[0], design[1])


def _failed_design(design: tuple[dict[str, float], dict[str, str]], message: str) -> Evaluation:
    return Evaluation(values=dict(design[0]), parts=dict(design[1]), error=message)


def _failed_solve(item: tuple[float, ...], message: str) -> LocalSolve:
    failed = Evaluation(values={}, error=message)
    return LocalSolve(start={}, best=failed, history=(failed,), success=False, message=message)


def _starts(study: Study, start: Mapping[str, float]) -> list[tuple[float, ...]]:
    """The unit-scaled starting points: the start, then a seeded scrambled Sobol sequence."""
    from scipy.stats import qmc

    variables = study.variables
    first = tuple((start[v.name] - v.lower) / (v.upper - v.lower) for v in variables)
    first += (0.0,) * len(study.choices)
    points = [first]
    extra = study.optimise.starts - 1
    if extra > 0 and variables:
        m = max(1, math.ceil(math.log2(extra)))
        sobol = qmc.Sobol(len(variables), scramble=True,
                          seed=np.random.default_rng(study.optimise.seed)).random_base2(m)
        points += [tuple(row) + (0.0,) * len(study.choices) for row in sobol[:extra].tolist()]
    return points


def optimise(model: DesignModel, study: Study, *, runner: Runner | None = None,
             on_done: Callable[[int], None] | None = None) -> OptimisationResult:
    """Find the design that minimises the study's objective within its constraints.

    Parameters
    ----------
    model : DesignModel
    study : Study
        Its ``variables`` (bounds, optional start), ``choices``, ``objective``,
        ``constraints``, ``optimise`` (method, starts, seed) and ``pareto``.
    runner : Runner, optional
        Where the solves run (one task per starting point); default in-process.
    on_done : callable, optional
        Called with 1 as each solve finishes.

    Returns
    -------
    OptimisationResult
        Reproducible for a given study (seeded); the same in-process or on a cluster.

    Raises
    ------
    ModelError
        A study that does not fit the model (:func:`~vibiso.study.spec.check_study`).
    AnalysisError
        A study with nothing to vary or no objective, or whose start fails to evaluate.
    """
    system = model.system(dict(model.parameters))
    check_study(study, model.parameters, system)
    if not study.variables and not study.choices:
        raise AnalysisError(f"{study.file or 'the study'}: nothing to optimise: give "
                            "[variables] or [[choices]]")
    if not study.objective.terms:
        raise AnalysisError(f"{study.file or 'the study'}: no [objective]")
    start_values = {v.name: (model.parameters[v.name] if v.start is None else v.start)
                    for v in study.variables}
    start_parts = {c.name: c.catalogue.parts[0].part for c in study.choices}
    start = evaluate(model, study, start_values, start_parts)
    if not start.ok:
        raise AnalysisError(f"the start design cannot be evaluated: {start.error}")
    method = study.optimise.method or ("differential_evolution" if study.choices else "SLSQP")
    if study.choices and method != "differential_evolution":
        raise AnalysisError(f"{study.file or 'the study'}: optimise.method: catalogue choices "
                            'need method = "differential_evolution"')
    runner = runner or Runner()
    names = study.constraints.names
    goal = _Goal()
    solves = _solve(model, study, goal, method, _starts(study, start_values), runner, on_done)
    best = _best([start, *(s.best for s in solves)], goal, names)
    pareto: tuple[Evaluation, ...] = ()
    if study.pareto is not None:
        pareto = _pareto(model, study, method, start_values, runner)
    n = len(study.variables)
    if method != "differential_evolution" and n:
        method += (" (analytic gradients)" if analytic_gradients(study)
                   and hasattr(model, "tangent") else " (finite-difference gradients)")
    return OptimisationResult(
        parameters={k: best.values[k] for k in study.variable_names}, parts=dict(best.parts),
        start=start, best=best, solves=tuple(solves), pareto=pareto,
        method=f"{method} from {len(solves)} start(s), {runner.method}" if n else
        f"{method}, {runner.method}", constraint_names=names,
        pareto_terms=study.pareto.objectives if study.pareto is not None else ())


def _solve(model: DesignModel, study: Study, goal: _Goal, method: str,
           starts: list[tuple[float, ...]], runner: Runner,
           on_done: Callable[[int], None] | None) -> list[LocalSolve]:
    if method == "differential_evolution":
        # in this process; the runner evaluates each generation's designs
        solve = _global(model, study, goal, starts[0], runner)
        if on_done is not None:
            on_done(1)
        return [solve]
    task = partial(_local, model, study, goal, method)
    return runner.map(task, starts, on_error=_failed_solve, on_done=on_done)


def _pareto(model: DesignModel, study: Study, method: str, start: Mapping[str, float],
            runner: Runner) -> tuple[Evaluation, ...]:
    """The front of two terms: minimise the first with the second bounded at levels
    between its values at the two single-term optima (the epsilon-constraint method)."""
    assert study.pareto is not None
    first, second = study.pareto.objectives
    names = study.constraints.names
    starts = _starts(study, start)

    def single(term: str) -> Evaluation:
        goal = _Goal(weights=((term, 1.0),))
        return _best([s.best for s in _solve(model, study, goal, method, starts, runner, None)],
                     goal, names)

    a, b = single(first), single(second)
    levels = np.linspace(b.terms[second], a.terms[second], study.pareto.points)[1:-1]
    front = [b]
    for level in levels:
        goal = _Goal(weights=((first, 1.0),), bound=(second, float(level)))
        solves = _solve(model, study, goal, method, starts, runner, None)
        front.append(_best([s.best for s in solves], goal, names))
    front.append(a)
    return tuple(sorted(front, key=lambda e: e.terms[first]))
