"""vibiso: machinery vibration isolation by the generalised matrix method.

Rigid bodies (machines, rafts, the intermediate masses of two-stage mounts)
joined to each other and to a rigid foundation by isolators of arbitrary
location, orientation, stiffness and damping.

>>> import vibiso
>>> system = vibiso.load("examples/paper_two_stage.toml")    # doctest: +SKIP
>>> system.modes().frequencies_hz[:3].round(2)                # doctest: +SKIP
array([3.46, 4.93, 7.55])
"""

from importlib.metadata import PackageNotFoundError, version

from .analysis.base_motion import BaseMotion, acceleration_transmissibility, base_motion_response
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
from .analysis.forcing import Forcing, ForcingCheck, check_forcing
from .analysis.foundation import (
    Foundation,
    FoundationModel,
    FoundationResponse,
    foundation_response,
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
from .analysis.static import IsolatorLoads, LoadCase, StaticResult, solve_static
from .engine.assembly import Matrices, assemble
from .engine.elements import ElementMap
from .engine.modes import EffectiveMass, Modes, effective_mass, solve_modes
from .errors import (
    AnalysisError,
    FrequencyTableWarning,
    IllConditionedWarning,
    ModelError,
    RigidBodyModeWarning,
    VibisoError,
    VibisoWarning,
)
from .io import load
from .model.builders import rafted, single_stage, two_stage, two_stage_isolator
from .model.frequency_table import FrequencyTable
from .model.system import GROUND, Isolator, RigidBody, System, isolator_axes

try:
    __version__ = version("vibiso")
except PackageNotFoundError:  # running from a source tree without installing
    __version__ = "0+unknown"

__all__ = [
    "__version__",
    "load",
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
    "ElementMap",
    "assemble",
    "Modes",
    "EffectiveMass",
    "solve_modes",
    "effective_mass",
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
    "InsertionLoss",
    "insertion_loss",
    "rigid_insertion_loss",
    "VibisoError",
    "ModelError",
    "AnalysisError",
    "VibisoWarning",
    "RigidBodyModeWarning",
    "FrequencyTableWarning",
    "IllConditionedWarning",
]
