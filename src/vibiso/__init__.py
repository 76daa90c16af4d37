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

from .engine.assembly import Matrices, assemble
from .analysis.base_motion import BaseMotion, acceleration_transmissibility, base_motion_response
from .model.builders import rafted, single_stage, two_stage, two_stage_isolator
from .errors import (AnalysisError, ModelError, RigidBodyModeWarning, VibisoError,
                     VibisoWarning)
from .analysis.excitation import (EngineOrder, LoadResponse, PointLoad, Unbalance, load_response,
                         order_response, unbalance_response)
from .analysis.harmonic import HarmonicResponse
from .analysis.foundation.coupling import Foundation, FoundationResponse, foundation_response
from .analysis.foundation.insertion import InsertionLoss, insertion_loss, rigid_insertion_loss
from .io import load
from .engine.modes import Modes, solve_modes
from .model.system import GROUND, Isolator, RigidBody, System, isolator_axes
from .analysis.random_vibration import RandomResponse, random_response
from .analysis.response import FrequencyResponse, TransmittedForces, frf, transmitted_forces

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
    "single_stage",
    "two_stage",
    "two_stage_isolator",
    "rafted",
    "Matrices",
    "assemble",
    "Modes",
    "solve_modes",
    "HarmonicResponse",
    "FrequencyResponse",
    "TransmittedForces",
    "frf",
    "transmitted_forces",
    "PointLoad",
    "Unbalance",
    "EngineOrder",
    "BaseMotion",
    "LoadResponse",
    "RandomResponse",
    "load_response",
    "unbalance_response",
    "order_response",
    "base_motion_response",
    "acceleration_transmissibility",
    "random_response",
    "Foundation",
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
]
