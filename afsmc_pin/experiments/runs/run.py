"""Run one experiment and write its results: log.npz, metrics.json, config.yaml, plots."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from afsmc_pin.experiments.config import ExperimentConfig
from afsmc_pin.experiments.runs.build import Experiment, build_experiment
from afsmc_pin.experiments.runs.metrics import (
    arm_metrics,
    compute_metrics,
    event_metrics,
    run_warnings,
    tool_tilt_deg,
)
from afsmc_pin.output_files import atomic_write_text, output_errors, staged_outputs
from afsmc_pin.simulation.log import save_log


@dataclass(frozen=True)
class RunResult:
    """Outcome of :func:`run_experiment`.

    Attributes
    ----------
    arrays : the log.
    meta : run metadata (axes, names, status...), also stored in the log.
    metrics : the metrics (also ``metrics.json``).
    out_dir : where results were written, or None.
    """

    arrays: dict[str, np.ndarray]
    meta: dict[str, Any]
    metrics: dict[str, Any]
    out_dir: Path | None

    @property
    def status(self) -> str:
        """``completed``, ``contact_lost``, ``diverged`` or ``interrupted``."""
        return str(self.meta["status"])

    @property
    def message(self) -> str:
        """Why the run did not complete (empty if it did)."""
        return str(self.meta["message"])


def resolved_config(experiment: Experiment) -> dict[str, Any]:
    """The config as run: defaults filled in, the URDF paths made absolute."""
    data = experiment.config.model_dump(mode="json", by_alias=True)
    urdf_path = experiment.robot.source.urdf_path
    if data["robot"]["urdf"] is not None and urdf_path is not None:
        data["robot"]["urdf"] = str(urdf_path)
        data["robot"]["package_dirs"] = [str(p) for p in experiment.robot.source.package_dirs]
    data["controller"] = dict(experiment.controller_section)
    return data


def surface_geometry(
    experiment: Experiment, arrays: dict[str, np.ndarray]
) -> tuple[np.ndarray, np.ndarray | None]:
    """The true inward normal at each logged contact point (N, 3), and the tool's tilt error.

    The tilt error [deg] (N,) is |angle of the tool axis to the inward normal − the tilt
    asked for| when the position reference turns the tool with the surface
    (``orientation: normal``), NaN while the tool turns onto the normal at the start; else
    None. Before the first row (nothing logged) the normal at the start point.
    """
    surface = experiment.contact_model.surface
    points = arrays.get("position_world")
    if points is None or len(points) == 0:
        start = experiment.plant.contact_state(experiment.q0, experiment.v0).position_world
        return -np.asarray(surface.normal_at(start), dtype=float), None
    normal_in = -np.array([surface.normal_at(point) for point in points])
    tool = getattr(experiment.references.position, "tool", None)
    if tool is None:
        return normal_in, None
    axes = list(experiment.task.axes)
    tilt = tool_tilt_deg(
        arrays["x"], axes, experiment.task.orientation_origin, tool.tool_axis, normal_in
    )
    error = np.abs(tilt - tool.params.tilt)
    if np.linalg.norm(tool.alignment) > 0.0:
        error[arrays["t"] < tool.params.align_duration] = np.nan
    return normal_in, error


def run_experiment(
    config: ExperimentConfig,
    base_dir: Path,
    out_dir: Path | None = None,
    plots: bool = True,
    progress: Callable[[float], None] | None = None,
    on_step: Callable[[dict[str, Any]], None] | None = None,
    stop: Callable[[], bool] | None = None,
) -> RunResult:
    """Build and simulate an experiment; write its results into ``out_dir`` if given.

    Parameters
    ----------
    config : validated experiment config.
    base_dir : directory relative paths in the config are resolved against.
    out_dir, plots, progress, on_step, stop : see :func:`simulate_experiment`.
    """
    experiment = build_experiment(config, base_dir)
    return simulate_experiment(experiment, out_dir, plots, progress, on_step, stop)


def simulate_experiment(
    experiment: Experiment,
    out_dir: Path | None = None,
    plots: bool = True,
    progress: Callable[[float], None] | None = None,
    on_step: Callable[[dict[str, Any]], None] | None = None,
    stop: Callable[[], bool] | None = None,
) -> RunResult:
    """Simulate a built experiment; write its results into ``out_dir`` if given.

    A run that diverges, loses contact or is interrupted (``stop``) still writes everything
    it logged; ``meta["partial"]`` is True when the run ended before its duration. Each file
    is replaced atomically (a reader never sees half a file), and all of them together once
    every one is written (:func:`~afsmc_pin.output_files.staged_outputs`).

    Parameters
    ----------
    experiment : the built experiment (see :func:`build_experiment`).
    out_dir : results directory (created), or None to keep results in memory only.
    plots : write the PNG plots.
    progress : called with the simulated time [s] as the run advances.
    on_step : called with each logged row at each control instant (live viewers).
    stop : asked before every control instant; True interrupts the run (status
        ``interrupted``, the partial log written as usual).
    """
    from afsmc_pin.compiled import compile_seconds

    config = experiment.config
    start, compiled_before = time.perf_counter(), compile_seconds()
    result = experiment.simulator.run(experiment.q0, experiment.v0, progress, on_step, stop)
    wall_time = time.perf_counter() - start
    compile_time = compile_seconds() - compiled_before
    normal_in, tilt_error = surface_geometry(experiment, result.arrays)
    metrics = compute_metrics(
        result.arrays,
        list(experiment.task.axes),
        experiment.task.from_world(normal_in),
        result.contact_loss_time,
        wall_time,
        result.status,
        config.task,
        tilt_error,
        compile_time,
        experiment.build_compile_time,
    )
    events = experiment.simulator.events.records()
    if result.arrays:
        metrics.update(arm_metrics(result.arrays, experiment.robot, experiment.task))
    if result.arrays and events:
        metrics["events"] = event_metrics(result.arrays, events)
    metrics["warnings"] = run_warnings(metrics, config.simulation.max_saturated_fraction)
    meta = {
        "name": config.name,
        "status": result.status,
        "partial": result.status != "completed",
        "task": metrics["task"],
        "message": result.message,
        "contact_loss_time": result.contact_loss_time,
        "axes": list(experiment.task.axes),
        "joint_names": experiment.robot.joint_names,
        "frame": experiment.task.frame,
        "controller": experiment.controller_label,
        "control_period": experiment.controller.period,
        "events": events,
    }
    if out_dir is not None:
        out_dir = Path(out_dir)
        with output_errors(out_dir):
            out_dir.mkdir(parents=True, exist_ok=True)
        # All files are written before any replaces its predecessor: a full disk leaves the
        # previous run's outputs as they were, not half old and half new.
        with staged_outputs():
            save_log(out_dir / "log.npz", result.arrays, meta)
            atomic_write_text(out_dir / "metrics.json", json.dumps(metrics, indent=2) + "\n")
            atomic_write_text(
                out_dir / "config.yaml",
                yaml.safe_dump(resolved_config(experiment), sort_keys=False),
            )
            if plots and result.arrays:
                from afsmc_pin.experiments.reports.plots import plot_run

                plot_run(result.arrays, list(experiment.task.axes), out_dir, events)
    return RunResult(result.arrays, meta, metrics, out_dir)
