"""vibiso: machinery vibration isolation by the generalised matrix method.

Rigid bodies (machines, rafts, the intermediate masses of two-stage mounts)
joined to each other and to a rigid foundation by isolators of arbitrary
location, orientation, stiffness and damping.

>>> import vibiso
>>> system = vibiso.load("examples/paper_two_stage.toml")    # doctest: +SKIP
>>> solve_modes(system).frequencies_hz[:3].round(2)                # doctest: +SKIP
array([3.46, 4.93, 7.55])
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .errors import (
    AnalysisError,
    CoarseRecordWarning,
    FrequencyTableWarning,
    IllConditionedWarning,
    ModelError,
    RepeatedModeWarning,
    RigidBodyModeWarning,
    ShockBasisWarning,
    VibisoError,
    VibisoWarning,
)

if TYPE_CHECKING:  # the same names, imported on first use by __getattr__ below
    from .analysis.base_motion import (
        BaseMotion,
        acceleration_transmissibility,
        base_motion_response,
    )
    from .analysis.decoupling import (
        DecouplingCheck,
        ElasticCentre,
        FrameEnergy,
        PrincipalAxes,
        Purity,
        TorqueRollAxis,
        check_decoupling,
        elastic_centre,
        frame_axes,
        frame_energy,
        principal_axes,
        purity,
        torque_roll_axis,
    )
    from .analysis.excitation import (
        EngineOrder,
        LoadResponse,
        OrderResponse,
        PointLoad,
        Unbalance,
        load_response,
        order_response,
        unbalance_response,
    )
    from .analysis.forcing import ForcingCheck, check_forcing
    from .analysis.foundation import (
        FoundationModel,
        FoundationResponse,
        foundation_response,
        plate_foundation,
        springs_foundation,
    )
    from .analysis.foundation.insertion import InsertionLoss, insertion_loss, rigid_insertion_loss
    from .analysis.harmonic import HarmonicResponse
    from .analysis.random_vibration import RandomResponse, random_response
    from .analysis.response import (
        FrequencyResponse,
        TransmittedForces,
        TransmittedSummary,
        frf,
        transmitted_forces,
        transmitted_summary,
    )
    from .analysis.sensitivity import Sensitivities, sensitivities
    from .analysis.shock.case import run_shock_cases
    from .analysis.shock.result import Exceedance, Peak, ShockResponse
    from .analysis.shock.spectrum import (
        DesignSpectrum,
        ResponseSpectrumCheck,
        combine_modes,
        response_spectrum_check,
    )
    from .analysis.shock.srs import ShockSpectrum, shock_response_spectrum
    from .analysis.shock.transient import shock_response
    from .analysis.static import IsolatorLoads, StaticResult, solve_static
    from .engine.assembly import Matrices, SparseMatrices, assemble
    from .engine.elements import ElementMap
    from .engine.modes import EffectiveMass, Modes, effective_mass, solve_modes, strain_energy
    from .engine.plan import Plan
    from .engine.tangent import SystemTangent
    from .io.catalogue import Catalogue, CataloguePart, read_catalogue
    from .io.design_spectrum_csv import read_design_spectra
    from .io.expressions import Expression
    from .io.parametrised import ExpressionSite, ParametrisedModel, load
    from .io.shock_record import read_record
    from .model.builders import rafted, single_stage, two_stage, two_stage_isolator
    from .model.cases import Forcing, LoadCase
    from .model.foundation import Foundation
    from .model.frequency_table import FrequencyTable
    from .model.points import Point
    from .model.pulses import PULSE_SHAPES, Pulse, Record
    from .model.shock import ShockCase
    from .model.system import GROUND, Isolator, RigidBody, System, isolator_axes
    from .study.evaluate import (
        DesignModel,
        Evaluation,
        Perturbation,
        evaluate,
    )
    from .study.optimise import (
        LocalSolve,
        OptimisationResult,
        optimise,
    )
    from .study.runner import (
        Runner,
    )
    from .study.spec import (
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
    from .study.sweep import (
        SweepResult,
        run_sweep,
    )
    from .study.tolerance import (
        Statistics,
        ToleranceResult,
        run_tolerance,
    )

#: Where each public name lives.  ``import vibiso`` imports none of these modules:
#: a name's module is imported on its first use (``vibiso.System``, ``from vibiso
#: import frf``), so the command line and a script pay only for what they use.
_LAZY = {
    "load": ".io.parametrised",
    "ParametrisedModel": ".io.parametrised",
    "ExpressionSite": ".io.parametrised",
    "Expression": ".io.expressions",
    "sensitivities": ".analysis.sensitivity",
    "Sensitivities": ".analysis.sensitivity",
    "SystemTangent": ".engine.tangent",
    "System": ".model.system",
    "RigidBody": ".model.system",
    "Isolator": ".model.system",
    "GROUND": ".model.system",
    "isolator_axes": ".model.system",
    "FrequencyTable": ".model.frequency_table",
    "single_stage": ".model.builders",
    "two_stage": ".model.builders",
    "two_stage_isolator": ".model.builders",
    "rafted": ".model.builders",
    "Matrices": ".engine.assembly",
    "SparseMatrices": ".engine.assembly",
    "ElementMap": ".engine.elements",
    "assemble": ".engine.assembly",
    "Modes": ".engine.modes",
    "EffectiveMass": ".engine.modes",
    "solve_modes": ".engine.modes",
    "effective_mass": ".engine.modes",
    "strain_energy": ".engine.modes",
    "Plan": ".engine.plan",
    "LoadCase": ".model.cases",
    "StaticResult": ".analysis.static",
    "IsolatorLoads": ".analysis.static",
    "solve_static": ".analysis.static",
    "Forcing": ".model.cases",
    "ForcingCheck": ".analysis.forcing",
    "check_forcing": ".analysis.forcing",
    "HarmonicResponse": ".analysis.harmonic",
    "FrequencyResponse": ".analysis.response",
    "TransmittedForces": ".analysis.response",
    "TransmittedSummary": ".analysis.response",
    "frf": ".analysis.response",
    "transmitted_forces": ".analysis.response",
    "transmitted_summary": ".analysis.response",
    "PointLoad": ".analysis.excitation",
    "Unbalance": ".analysis.excitation",
    "EngineOrder": ".analysis.excitation",
    "BaseMotion": ".analysis.base_motion",
    "LoadResponse": ".analysis.excitation",
    "OrderResponse": ".analysis.excitation",
    "RandomResponse": ".analysis.random_vibration",
    "load_response": ".analysis.excitation",
    "unbalance_response": ".analysis.excitation",
    "order_response": ".analysis.excitation",
    "base_motion_response": ".analysis.base_motion",
    "acceleration_transmissibility": ".analysis.base_motion",
    "random_response": ".analysis.random_vibration",
    "Foundation": ".model.foundation",
    "FoundationModel": ".analysis.foundation",
    "FoundationResponse": ".analysis.foundation",
    "foundation_response": ".analysis.foundation",
    "springs_foundation": ".analysis.foundation",
    "plate_foundation": ".analysis.foundation",
    "InsertionLoss": ".analysis.foundation.insertion",
    "insertion_loss": ".analysis.foundation.insertion",
    "rigid_insertion_loss": ".analysis.foundation.insertion",
    "Study": ".study.spec",
    "Variable": ".study.spec",
    "CatalogueChoice": ".study.spec",
    "Objective": ".study.spec",
    "Constraints": ".study.spec",
    "OptimiseOptions": ".study.spec",
    "ParetoSpec": ".study.spec",
    "ToleranceSpec": ".study.spec",
    "read_study": ".study.spec",
    "check_study": ".study.spec",
    "Catalogue": ".io.catalogue",
    "CataloguePart": ".io.catalogue",
    "read_catalogue": ".io.catalogue",
    "DesignModel": ".study.evaluate",
    "Evaluation": ".study.evaluate",
    "Perturbation": ".study.evaluate",
    "evaluate": ".study.evaluate",
    "Runner": ".study.runner",
    "SweepResult": ".study.sweep",
    "run_sweep": ".study.sweep",
    "OptimisationResult": ".study.optimise",
    "LocalSolve": ".study.optimise",
    "optimise": ".study.optimise",
    "ToleranceResult": ".study.tolerance",
    "Statistics": ".study.tolerance",
    "run_tolerance": ".study.tolerance",
    "PrincipalAxes": ".analysis.decoupling",
    "TorqueRollAxis": ".analysis.decoupling",
    "FrameEnergy": ".analysis.decoupling",
    "Purity": ".analysis.decoupling",
    "ElasticCentre": ".analysis.decoupling",
    "DecouplingCheck": ".analysis.decoupling",
    "principal_axes": ".analysis.decoupling",
    "torque_roll_axis": ".analysis.decoupling",
    "frame_axes": ".analysis.decoupling",
    "frame_energy": ".analysis.decoupling",
    "purity": ".analysis.decoupling",
    "elastic_centre": ".analysis.decoupling",
    "check_decoupling": ".analysis.decoupling",
    # shock (issue 11)
    "PULSE_SHAPES": ".model.pulses",
    "Pulse": ".model.pulses",
    "Record": ".model.pulses",
    "read_record": ".io.shock_record",
    "shock_response": ".analysis.shock.transient",
    "ShockResponse": ".analysis.shock.result",
    "Peak": ".analysis.shock.result",
    "Exceedance": ".analysis.shock.result",
    "ShockCase": ".model.shock",
    "run_shock_cases": ".analysis.shock.case",
    "Point": ".model.points",
    # shock spectra and the response-spectrum design check (issue 11)
    "ShockSpectrum": ".analysis.shock.srs",
    "shock_response_spectrum": ".analysis.shock.srs",
    "DesignSpectrum": ".analysis.shock.spectrum",
    "ResponseSpectrumCheck": ".analysis.shock.spectrum",
    "response_spectrum_check": ".analysis.shock.spectrum",
    "combine_modes": ".analysis.shock.spectrum",
    "read_design_spectra": ".io.design_spectrum_csv",
}
#: The subpackages that ``import vibiso`` made attributes of it by importing them.
_SUBPACKAGES = ("analysis", "engine", "io", "model")


def __getattr__(name: str) -> object:
    """A public name on first use: import its module and keep the name here."""
    from importlib import import_module

    if name == "__version__":
        from .version import version

        value: object = version()
    elif name in _LAZY:
        value = getattr(import_module(_LAZY[name], __name__), name)
    elif name in _SUBPACKAGES:
        # ``vibiso.analysis.response`` after a bare ``import vibiso``, as when this
        # module imported every analysis: import them all, then the subpackage is here.
        for module in dict.fromkeys(_LAZY.values()):
            import_module(module, __name__)
        return import_module(f".{name}", __name__)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


__all__ = [
    "__version__",
    "load",
    "ParametrisedModel",
    "ExpressionSite",
    "Expression",
    "sensitivities",
    "Sensitivities",
    "SystemTangent",
    "System",
    "RigidBody",
    "Isolator",
    "GROUND",
    "isolator_axes",
    "FrequencyTable",
    "single_stage",
    "two_stage",
    "two_stage_isolator",
    "rafted",
    "Matrices",
    "SparseMatrices",
    "ElementMap",
    "assemble",
    "Modes",
    "EffectiveMass",
    "solve_modes",
    "effective_mass",
    "strain_energy",
    "Plan",
    "LoadCase",
    "StaticResult",
    "IsolatorLoads",
    "solve_static",
    "Forcing",
    "ForcingCheck",
    "check_forcing",
    "HarmonicResponse",
    "FrequencyResponse",
    "TransmittedForces",
    "TransmittedSummary",
    "frf",
    "transmitted_forces",
    "transmitted_summary",
    "PointLoad",
    "Unbalance",
    "EngineOrder",
    "BaseMotion",
    "LoadResponse",
    "OrderResponse",
    "RandomResponse",
    "load_response",
    "unbalance_response",
    "order_response",
    "base_motion_response",
    "acceleration_transmissibility",
    "random_response",
    "Foundation",
    "FoundationModel",
    "FoundationResponse",
    "foundation_response",
    "springs_foundation",
    "plate_foundation",
    "InsertionLoss",
    "insertion_loss",
    "rigid_insertion_loss",
    "Study",
    "Variable",
    "CatalogueChoice",
    "Objective",
    "Constraints",
    "OptimiseOptions",
    "ParetoSpec",
    "ToleranceSpec",
    "read_study",
    "check_study",
    "Catalogue",
    "CataloguePart",
    "read_catalogue",
    "DesignModel",
    "Evaluation",
    "Perturbation",
    "evaluate",
    "Runner",
    "SweepResult",
    "run_sweep",
    "OptimisationResult",
    "LocalSolve",
    "optimise",
    "ToleranceResult",
    "Statistics",
    "run_tolerance",
    "PrincipalAxes",
    "TorqueRollAxis",
    "FrameEnergy",
    "Purity",
    "ElasticCentre",
    "DecouplingCheck",
    "principal_axes",
    "torque_roll_axis",
    "frame_axes",
    "frame_energy",
    "purity",
    "elastic_centre",
    "check_decoupling",
    "VibisoError",
    "ModelError",
    "AnalysisError",
    "VibisoWarning",
    "RigidBodyModeWarning",
    "FrequencyTableWarning",
    "IllConditionedWarning",
    "RepeatedModeWarning",
    # shock (issue 11)
    "PULSE_SHAPES",
    "Pulse",
    "Record",
    "read_record",
    "shock_response",
    "ShockResponse",
    "Peak",
    "Exceedance",
    "ShockCase",
    "run_shock_cases",
    "Point",
    # shock spectra and the response-spectrum design check (issue 11)
    "ShockSpectrum",
    "shock_response_spectrum",
    "DesignSpectrum",
    "ResponseSpectrumCheck",
    "response_spectrum_check",
    "combine_modes",
    "read_design_spectra",
    "CoarseRecordWarning",
    "ShockBasisWarning",
]
