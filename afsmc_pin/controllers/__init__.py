"""Controllers (plugins registered by name) and the shared sliding-mode algebra."""

from afsmc_pin.controllers.controller import (
    CONTROLLERS,
    Controller,
    ControllerContext,
    ControllerParams,
)
from afsmc_pin.controllers.estimation.environment_estimate import (
    EnvironmentEstimate,
    ForceDirections,
)
from afsmc_pin.controllers.estimation.online_environment_estimate import OnlineEnvironmentEstimate
from afsmc_pin.controllers.estimation.online_estimator import (
    ESTIMATORS,
    EnvironmentPrior,
    OnlineEstimator,
)
from afsmc_pin.controllers.estimation.rls_environment import RLSEnvironment
from afsmc_pin.controllers.gains.gain import (
    Gain,
    MatrixGain,
    gain_matrix,
    gain_rows,
    gain_vector,
)
from afsmc_pin.controllers.measurement.feedback import Feedback
from afsmc_pin.controllers.measurement.sensing import (
    FilteredDerivative,
    SensingOptions,
    TaskMeasurement,
)
from afsmc_pin.controllers.sliding_mode.afsmc import AFSMC, AFSMCParams
from afsmc_pin.controllers.sliding_mode.decomposition import (
    Decomposition,
    damped_pseudo_inverse,
    decompose,
)
from afsmc_pin.controllers.sliding_mode.ideal import IdealParams, IdealSMC
from afsmc_pin.controllers.sliding_mode.reference_motion import ReferenceMotion
from afsmc_pin.controllers.sliding_mode.sliding_mode_controller import (
    SlidingModeController,
    SlidingModeParams,
    SlidingVariable,
)
from afsmc_pin.controllers.sliding_mode.sliding_surface import SlidingSurface
from afsmc_pin.controllers.sliding_mode.smc import SMC, SMC2, SMC2Params, SMCParams
from afsmc_pin.controllers.sliding_mode.switching import SWITCHING_FUNCTIONS
from afsmc_pin.controllers.sliding_mode.tsk_fuzzy import (
    MEMBERSHIP_PRESETS,
    PAPER_AS_PRINTED,
    PAPER_STEEP,
    MembershipFunction,
    TSKFuzzy,
)
from afsmc_pin.controllers.task_space.hybrid_pid import HybridPID, HybridPIDParams
from afsmc_pin.controllers.task_space.impedance import Impedance, ImpedanceParams
from afsmc_pin.controllers.task_space.task_space_controller import (
    ForceSelection,
    TaskSpaceController,
    TaskSpaceParams,
    TaskSpaceStep,
    force_selection,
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
    "MatrixGain",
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
    "gain_matrix",
    "gain_rows",
    "gain_vector",
]
