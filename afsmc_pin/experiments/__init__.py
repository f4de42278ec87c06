"""Experiments: the config schema, single runs, studies, their executors and reports.

``config`` (the schema, plain data: it loads no runtime), ``runs/`` (one experiment: build,
run, metrics, verdict), ``studies/`` (sweeps, comparisons, Monte Carlo, acceptance),
``executors/`` (serial, process pool, dask) and ``reports/`` (documents, tables, plots).
The names below are imported on first use (:mod:`afsmc_pin.lazy`).
"""

from typing import TYPE_CHECKING

from afsmc_pin.lazy import lazy_exports

if TYPE_CHECKING:  # the public names, imported on first use (afsmc_pin.lazy)
    from afsmc_pin.experiments.config import (
        DEFAULT_CONFIG,
        ControllerConfig,
        ExperimentConfig,
        apply_overrides,
        load_config,
        parse_config,
    )
    from afsmc_pin.experiments.runs.build import Experiment, build_experiment
    from afsmc_pin.experiments.runs.controller_build import (
        ControllerSetup,
        JointInterface,
        build_controller_setup,
        load_controller,
    )
    from afsmc_pin.experiments.runs.metrics import compute_metrics
    from afsmc_pin.experiments.runs.run import RunResult, run_experiment, simulate_experiment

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
