"""Several controllers on one bench: same robot, environment, references, metrics.

A comparison is a sweep over ``controller.type`` (one case per controller label, see
:func:`~afsmc_pin.experiments.runs.build.controller_section`): every case runs the same config
with another controller, in worker processes. On top of the sweep's ``results.csv`` (one row
per controller, every metric) it writes ``comparison.md`` (the summary table) and overlay
plots of force, force error, position and torques.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from afsmc_pin.controllers.controller import CONTROLLERS
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import (
    DEFAULT_CONFIG,
    ExperimentConfig,
    load_config,
    parse_override,
)
from afsmc_pin.experiments.executors.executor import Executor
from afsmc_pin.experiments.reports.markdown import markdown_table
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.experiments.runs.metrics import TORQUE_TV_AFTER
from afsmc_pin.experiments.studies.sweep import Sweep
from afsmc_pin.experiments.studies.sweep_case import CaseResult
from afsmc_pin.experiments.studies.sweep_runner import run_sweep
from afsmc_pin.experiments.studies.sweep_table import SweepTable
from afsmc_pin.output_files import atomic_write_text, locked_output_dir
from afsmc_pin.robot.task_space import ORIENTATION_AXES
from afsmc_pin.simulation.log import load_log

#: The metric that shows chattering.
TORQUE_VARIATION_KEY = "torque_total_variation_after_0.1s_Nm_per_s"


class SummaryColumn(NamedTuple):
    """One column of the markdown summary: its header and how it is read from the metrics."""

    header: str
    value: Callable[[dict[str, Any]], Any]


def _largest(values: Any) -> float | None:
    """The largest of a list or mapping of numbers (None entries skipped), or None."""
    items = values.values() if isinstance(values, dict) else values
    numbers = [float(v) for v in items if v is not None]
    return max(numbers) if numbers else None


#: The summary table (``results.csv`` has every metric, per joint and per axis).
SUMMARY_COLUMNS = (
    SummaryColumn("status", lambda m: m["status"]),
    SummaryColumn("F overshoot [%]", lambda m: m["force_overshoot_percent"]),
    SummaryColumn("F settling (±2 %) [s]", lambda m: m["force_settling_time_s"]),
    SummaryColumn("steady mean abs F error [N]", lambda m: m["force_steady_mean_abs_error_N"]),
    SummaryColumn("F final [N]", lambda m: m["force_final_N"]),
    SummaryColumn("F max [N]", lambda m: m["force_max_N"]),
    SummaryColumn(
        "max tangential x error after 3 s [mm]",
        lambda m: _scaled(_largest(m["position_max_abs_error_after_3s_m"]), 1e3),
    ),
    SummaryColumn("max abs τ [N·m]", lambda m: _largest(m["torque_max_abs_Nm"])),
    SummaryColumn(
        "τ total variation after 0.1 s [N·m/s]",
        lambda m: _largest(m[TORQUE_VARIATION_KEY]),
    ),
)


def _scaled(value: float | None, factor: float) -> float | None:
    return None if value is None else value * factor


#: The built-in controllers in the order tables list them: the paper's, then the classical.
BUILT_IN_ORDER = ("afsmc", "smc1", "smc2", "ideal", "hybrid_pid", "impedance")


def default_labels(config: ExperimentConfig) -> list[str]:
    """Every registered controller, then the ``controllers`` labels that are not one.

    Registered controllers come in :data:`BUILT_IN_ORDER`, then any others by name.
    """
    registered = CONTROLLERS.names()
    ordered = [name for name in BUILT_IN_ORDER if name in registered]
    ordered += [name for name in registered if name not in BUILT_IN_ORDER]
    return ordered + [label for label in config.controllers if label not in registered]


def check_labels(config: ExperimentConfig, labels: Sequence[str]) -> list[str]:
    """The labels, checked: each a ``controllers`` label or a controller name, none twice."""
    checked: list[str] = []
    for label in labels:
        if label in checked:
            raise ConfigError("--controllers", f"'{label}' is listed twice")
        if label not in config.controllers:
            CONTROLLERS.get(label, "--controllers")
        checked.append(label)
    if not checked:
        raise ConfigError("--controllers", "no controller to compare")
    return checked


@dataclass(frozen=True)
class Comparison:
    """The results of :func:`compare_controllers`.

    Attributes
    ----------
    labels : the controllers, in the order they were given.
    table : the sweep's table (one case per label, every metric).
    out_dir : the results directory.
    """

    labels: tuple[str, ...]
    table: SweepTable
    out_dir: Path

    @property
    def results(self) -> dict[str, CaseResult]:
        """Each label and its controller's run."""
        return dict(zip(self.labels, self.table.results, strict=True))

    def log(self, label: str) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """The log and meta of one controller's run (``<out_dir>/case_NNN/log.npz``)."""
        result = self.results[label]
        if result.out_dir is None or not (result.out_dir / "log.npz").is_file():
            raise ConfigError("--controllers", f"'{label}' has no log ({result.message})")
        return load_log(result.out_dir / "log.npz")

    def markdown(self) -> str:
        """The summary table (:data:`SUMMARY_COLUMNS`) in markdown, one row per controller."""
        rows = []
        for label, result in self.results.items():
            if not result.metrics:
                cells = [result.status] + ["—"] * (len(SUMMARY_COLUMNS) - 1)
            else:
                cells = [_format_cell(column.value(result.metrics)) for column in SUMMARY_COLUMNS]
            rows.append([label, *cells])
        header = ["controller", *(column.header for column in SUMMARY_COLUMNS)]
        return "\n".join(markdown_table(header, rows))


def _format_cell(value: Any) -> str:
    if value is None:
        return "—"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def compare_controllers(
    config_path: str | Path | None = None,
    overrides: Sequence[str] = (),
    labels: Sequence[str] | None = None,
    out_dir: Path | None = None,
    workers: int = 1,
    progress: bool = True,
    plots: bool = True,
    executor: Executor | None = None,
) -> Comparison:
    """Run each controller on the experiment of ``config_path``; write the comparison.

    Every controller is built before anything runs, so a bad label or parameter stops the
    comparison at once (a :class:`ConfigError`).

    Parameters
    ----------
    config_path : experiment YAML; None for the paper's nominal case.
    overrides : ``dotted.key=value`` strings applied to every controller's run.
    labels : controllers to run: labels of ``controllers`` or registered names (default
        :func:`default_labels`).
    out_dir : results directory (default ``runs/NAME_compare``): ``results.csv``,
        ``comparison.md``, the overlay plots and one ``case_NNN/`` per controller; locked
        while the comparison writes (:func:`~afsmc_pin.output_files.locked_output_dir`).
    workers : worker processes (ignored if ``executor`` is given).
    progress : progress bar over the controllers (stderr).
    plots : write the overlay plots.
    executor : where the runs go (default: local processes, see :func:`make_executor`).
    """
    path = Path(config_path) if config_path is not None else DEFAULT_CONFIG
    config, base_dir = load_config(path, overrides)
    labels = check_labels(config, default_labels(config) if labels is None else labels)
    for label in labels:
        try:
            build_experiment(config, base_dir, label)
        except ConfigError as error:
            if not error.key.startswith("controller."):
                raise
            raise ConfigError(
                error.key,
                f"{error.message}, for '{label}' (keys under 'controller' apply to every "
                f"compared controller; give it under 'controllers.<label>' instead)",
            ) from None
    out_dir = Path(out_dir) if out_dir is not None else Path("runs") / f"{config.name}_compare"
    with locked_output_dir(out_dir):
        return _run_comparison(
            path, overrides, config, labels, out_dir, workers, progress, plots, executor
        )


def _run_comparison(
    path: Path,
    overrides: Sequence[str],
    config: ExperimentConfig,
    labels: list[str],
    out_dir: Path,
    workers: int,
    progress: bool,
    plots: bool,
    executor: Executor | None,
) -> Comparison:
    """Run the comparison's sweep into the locked ``out_dir``; write its table and plots."""
    sweep = Sweep(
        path,
        cases=[{"controller.type": label} for label in labels],
        overrides=dict(parse_override(text) for text in overrides),
        name=f"{config.name}_compare",
        description=f"controllers {', '.join(labels)} on '{config.name}'",
    )
    table = run_sweep(sweep, workers, out_dir, progress, executor=executor)
    comparison = Comparison(tuple(labels), table, out_dir)
    atomic_write_text(
        out_dir / "comparison.md",
        f"# {config.name}: {', '.join(labels)}\n\n{comparison.markdown()}\n\n"
        + "\n".join(
            f"- {label}: `{result.out_dir}`" for label, result in comparison.results.items()
        )
        + "\n",
    )
    if plots:
        plot_comparison(comparison)
    return comparison


def plot_comparison(comparison: Comparison) -> list[Path]:
    """Overlay plots of every run that has a log: force, force error, position, torques.

    Written into ``comparison.out_dir`` as ``force.png``, ``force_error.png``,
    ``position.png`` and ``torques.png`` (torques after :data:`TORQUE_TV_AFTER`, so that the
    initial kick of hundreds of N·m does not hide the chattering); returns their paths.
    """
    from afsmc_pin.experiments.reports.plots import save_time_figure, time_figure

    logs = {
        label: comparison.log(label)
        for label, result in comparison.results.items()
        if result.out_dir is not None and (result.out_dir / "log.npz").is_file()
    }
    if not logs:
        return []
    reference, meta = next(iter(logs.values()))
    axes_names = list(meta["axes"])

    # The smoother a run's torque, the higher it is drawn: a chattering run hides nothing.
    variation = {
        label: _largest(comparison.results[label].metrics.get(TORQUE_VARIATION_KEY, [])) or 0.0
        for label in logs
    }
    layer = {label: rank for rank, label in enumerate(sorted(logs, key=lambda k: -variation[k]))}

    def overlay(axis: Any, key: str, column: int, minus: str = "", after: float = 0.0) -> None:
        """Plot ``log[key][:, column]`` (minus ``log[minus][:, column]``) of every run."""
        for label, (log, _) in logs.items():
            keep = log["t"] >= after
            values = log[key][:, column] - (log[minus][:, column] if minus else 0.0)
            axis.plot(log["t"][keep], values[keep], label=label, linewidth=0.8, zorder=layer[label])

    paths = []
    figure, (axis,) = time_figure(1, "Contact force")
    overlay(axis, "F", 0)
    axis.plot(reference["t"], reference["F_d"][:, 0], "k--", label="F_d", linewidth=0.8)
    axis.set_ylabel("F [N]")
    paths.append((figure, "force.png"))
    figure, (axis,) = time_figure(1, "Force error")
    overlay(axis, "F", 0, minus="F_d")
    axis.set_ylabel("F − F_d [N]")
    paths.append((figure, "force_error.png"))
    figure, panels = time_figure(len(axes_names), "Task position")
    for i, (axis, name) in enumerate(zip(panels, axes_names, strict=True)):
        overlay(axis, "x", i)
        axis.plot(reference["t"], reference["x_d"][:, i], "k--", label=f"{name}_d", linewidth=0.8)
        axis.set_ylabel(f"{name} [{'rad' if name in ORIENTATION_AXES else 'm'}]")
    paths.append((figure, "position.png"))
    n = reference["tau"].shape[1]
    figure, panels = time_figure(n, f"Joint torques, t ≥ {TORQUE_TV_AFTER:g} s")
    for j, axis in enumerate(panels):
        overlay(axis, "tau", j, after=TORQUE_TV_AFTER)
        axis.set_ylabel(f"τ{j + 1} [N·m]")
    paths.append((figure, "torques.png"))
    written = []
    for figure, filename in paths:
        for axis in figure.axes:
            axis.legend(fontsize="small")
        written.append(save_time_figure(figure, comparison.out_dir / filename))
    return written
