"""Design studies: sweeps, optimisation and tolerance analysis of a parametrised model.

A study file (:mod:`vibiso.study.spec`) names the variables, objective and
constraints; each design is evaluated independently (:mod:`vibiso.study.evaluate`),
in-process or on a Dask cluster (:mod:`vibiso.study.runner`). See ``docs/studies.md``.
"""

from __future__ import annotations

from .evaluate import DesignModel, Evaluation, Perturbation, evaluate
from .optimise import LocalSolve, OptimisationResult, optimise
from .runner import Runner
from .spec import (
    CatalogueChoice,
    Constraints,
    Objective,
    OptimiseOptions,
    ParetoSpec,
    Study,
    ToleranceSpec,
    Variable,
    check_study,
    read_study,
)
from .sweep import SweepResult, run_sweep
from .tolerance import Statistics, ToleranceResult, run_tolerance

__all__ = ["Study", "Variable", "CatalogueChoice", "Objective", "Constraints", "OptimiseOptions",
           "ParetoSpec", "ToleranceSpec", "read_study", "check_study", "DesignModel", "Evaluation",
           "Perturbation", "evaluate", "Runner", "SweepResult", "run_sweep", "OptimisationResult",
           "LocalSolve", "optimise", "ToleranceResult", "Statistics", "run_tolerance"]
