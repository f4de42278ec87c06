"""Controllers (plugins registered by name) and the shared sliding-mode algebra."""

from afsmc_pin.controllers.afsmc import AFSMC, AFSMCParams
from afsmc_pin.controllers.controller import (
    CONTROLLERS,
    Controller,
    ControllerContext,
    ControllerParams,
)
from afsmc_pin.controllers.decomposition import Decomposition, damped_pseudo_inverse, decompose
from afsmc_pin.controllers.environment_estimate import EnvironmentEstimate, ForceDirections
from afsmc_pin.controllers.feedback import Feedback
from afsmc_pin.controllers.gains import Gain, gain_vector
from afsmc_pin.controllers.hybrid_pid import HybridPID, HybridPIDParams
from afsmc_pin.controllers.ideal import IdealParams, IdealSMC
from afsmc_pin.controllers.impedance import Impedance, ImpedanceParams
from afsmc_pin.controllers.online_environment_estimate import OnlineEnvironmentEstimate
from afsmc_pin.controllers.online_estimator import ESTIMATORS, EnvironmentPrior, OnlineEstimator
from afsmc_pin.controllers.reference_motion import (
    ReferenceMotion,
    pseudo_inverse_rate,
    reference_motion,
)
from afsmc_pin.controllers.rls_environment import RLSEnvironment
from afsmc_pin.controllers.sensing import FilteredDerivative, SensingOptions, TaskMeasurement
from afsmc_pin.controllers.sliding_mode import (
    SlidingModeController,
    SlidingModeParams,
    SlidingVariable,
)
from afsmc_pin.controllers.sliding_surface import SlidingSurface
from afsmc_pin.controllers.smc import SMC, SMC2, SMC2Params, SMCParams
from afsmc_pin.controllers.switching import SWITCHING_FUNCTIONS
from afsmc_pin.controllers.task_space_controller import (
    ForceSelection,
    TaskSpaceController,
    TaskSpaceParams,
    TaskSpaceStep,
    force_selection,
)
from afsmc_pin.controllers.tsk_fuzzy import (
    MEMBERSHIP_PRESETS,
    PAPER_AS_PRINTED,
    PAPER_STEEP,
    MembershipFunction,
    TSKFuzzy,
)

__all__ = [
    "ESTIMATORS",
    "EnvironmentPrior",
    "OnlineEnvironmentEstimate",
    "OnlineEstimator",
    "RLSEnvironment",
    "AFSMC",
    "CONTROLLERS",
    "MEMBERSHIP_PRESETS",
    "PAPER_AS_PRINTED",
    "PAPER_STEEP",
    "SMC",
    "SMC2",
    "SWITCHING_FUNCTIONS",
    "AFSMCParams",
    "Controller",
    "ControllerContext",
    "ControllerParams",
    "Decomposition",
    "EnvironmentEstimate",
    "Feedback",
    "FilteredDerivative",
    "ForceDirections",
    "ForceSelection",
    "Gain",
    "HybridPID",
    "HybridPIDParams",
    "IdealParams",
    "IdealSMC",
    "Impedance",
    "ImpedanceParams",
    "MembershipFunction",
    "ReferenceMotion",
    "SMC2Params",
    "SMCParams",
    "SensingOptions",
    "SlidingModeController",
    "SlidingModeParams",
    "SlidingSurface",
    "SlidingVariable",
    "TSKFuzzy",
    "TaskMeasurement",
    "TaskSpaceController",
    "TaskSpaceParams",
    "TaskSpaceStep",
    "damped_pseudo_inverse",
    "decompose",
    "force_selection",
    "gain_vector",
    "pseudo_inverse_rate",
    "reference_motion",
]
