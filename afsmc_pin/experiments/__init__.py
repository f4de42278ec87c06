"""Experiments: config schema, building, running, metrics, plots."""

from typing import TYPE_CHECKING

from afsmc_pin.lazy import lazy_exports

if TYPE_CHECKING:  # the public names, imported on first use (afsmc_pin.lazy)
    from afsmc_pin.experiments.build import Experiment, build_experiment
    from afsmc_pin.experiments.config import (
        DEFAULT_CONFIG,
        ControllerConfig,
        ExperimentConfig,
        apply_overrides,
        load_config,
        parse_config,
    )
    from afsmc_pin.experiments.controller_build import (
        ControllerSetup,
        JointInterface,
        build_controller_setup,
        load_controller,
    )
    from afsmc_pin.experiments.metrics import compute_metrics
    from afsmc_pin.experiments.run import RunResult, run_experiment, simulate_experiment

__all__ = [
    "DEFAULT_CONFIG",
    "ControllerConfig",
    "ControllerSetup",
    "Experiment",
    "ExperimentConfig",
    "JointInterface",
    "RunResult",
    "apply_overrides",
    "build_controller_setup",
    "build_experiment",
    "compute_metrics",
    "load_config",
    "load_controller",
    "parse_config",
    "run_experiment",
    "simulate_experiment",
]

__getattr__, __dir__ = lazy_exports(__name__, __file__, __all__)
