"""Acceptance of arms × controllers: whether every controller does the task on every arm.

For each experiment file and each controller, one run (a sweep over ``controller.type``, in
worker processes) judged by :func:`judge`: it completes, keeps contact, holds the
force (mean |F − F_d| over the last 2 s ≤ 5 % of F_d at the end of the run), tracks the
path (tangential error after 3 s ≤ 5 mm), holds the tool's orientation (when the task has
rotation axes: orientation error after 3 s ≤ :data:`ORIENTATION_ERROR_DEG`) and keeps every
joint inside its URDF range. The result is a markdown table (one row per arm, one column per
controller) and a CSV of every run's metrics.

A long-horizon acceptance (``duration`` given: every run lasts that long, e.g. 120 s) judges
the last half of each run instead, where a slow drift shows: max |F − F_d| within the
task's force tolerance (``task.force_tolerance``, default 5 % of F_d and at least 0.5 N),
tangential error ≤ 5 mm, orientation error ≤ :data:`ORIENTATION_ERROR_DEG` (rotation axes
only), and a null-space posture drift of at most :data:`POSTURE_DRIFT_RAD_PER_MIN`
(``null_space_posture_drift_rad_per_min``: how fast J⁻(q − q_d) walks over the last half,
measured between instants where the references repeat,
:func:`~afsmc_pin.experiments.runs.posture_drift.posture_drift`; arms with n > m only; a run
whose references neither repeat nor hold there is not judged on it and says so).

The orientation error is the angle of R R_dᵀ (the norm of the orientation rows of the task
error, :func:`~afsmc_pin.experiments.runs.verdict.orientation_error_deg`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

from afsmc_pin.experiments.executors.executor import Executor
from afsmc_pin.experiments.reports.markdown import markdown_table
from afsmc_pin.experiments.studies.sweep import Sweep
from afsmc_pin.experiments.studies.sweep_case import CaseResult
from afsmc_pin.experiments.studies.sweep_runner import run_sweeps
from afsmc_pin.experiments.studies.sweep_table import SweepTable

#: Mean |F − F_d| over the last 2 s, as a fraction of the final set-point F_d(end).
FORCE_ERROR_FRACTION = 0.05
#: Largest tangential position error after 3 s [m] (orientation rows are not counted).
TANGENTIAL_ERROR_M = 5e-3
#: Largest orientation error of the tool, as the path error (after 3 s; long horizon: over
#: the last half) [deg], when the task has rotation axes. Measured: the frictionless runs
#: reach 2.6° at most (impedance on kuka_iiwa_circle, after 3 s and over 60-120 s; every
#: other arm and controller ≤ 1.9°); with friction the controller does not know, 4.6° on
#: arms that pass every other criterion, 6.1° on xarm7_aligned; a TIAGo arm rolled by 67°
#: passed before orientation was judged. (5° turns a point 57 mm up the tool by the 5 mm
#: the path is allowed.)
ORIENTATION_ERROR_DEG = 5.0
#: Largest null-space posture drift of a long-horizon run, over its last half [rad/min].
POSTURE_DRIFT_RAD_PER_MIN = 0.01
#: The controllers judged by default.
DEFAULT_CONTROLLERS = ("afsmc", "smc1", "smc2", "ideal", "hybrid_pid", "impedance")
_POSITION_AXES = ("x", "y", "z")


class Verdict(NamedTuple):
    """How one run fared.

    Attributes
    ----------
    passed : every criterion holds.
    failures : the criteria that do not hold, one short phrase each.
    force_error_percent : mean |F − F_d| over the last 2 s in % of F_d, or None.
    tangential_error_mm : largest tangential position error after 3 s (long horizon: over
        the last half) [mm], or None.
    force_error_max_N : long horizon: max |F − F_d| over the last half [N], else None.
    posture_drift_mrad_per_min : long horizon: the null-space posture drift over the last
        half [mrad/min] (n > m, measured), else None.
    orientation_error_deg : largest orientation error after 3 s (long horizon: over the last
        half) [deg], or None (no rotation axis).
    posture_drift_unmeasured : long horizon, n > m: the references neither repeat nor hold
        over the last half, so the drift was not measured (nor judged).
    """

    passed: bool
    failures: tuple[str, ...]
    force_error_percent: float | None
    tangential_error_mm: float | None
    force_error_max_N: float | None = None
    posture_drift_mrad_per_min: float | None = None
    orientation_error_deg: float | None = None
    posture_drift_unmeasured: bool = False


def judge(result: CaseResult, long_horizon: bool = False) -> Verdict:
    """Apply the acceptance criteria (module docstring) to one run's status and metrics.

    ``long_horizon``: judge the last half of the run (the run's task window, set to it by
    :func:`run_acceptance`) as a long-horizon acceptance does.
    """
    metrics = result.metrics
    if result.status != "completed" or not metrics:
        reason = result.status if not result.message else f"{result.status}: {result.message}"
        return Verdict(False, (reason,), None, None)
    if long_horizon:
        return _judge_last_half(metrics)
    failures = []
    # Relative to the set-point, not to the force reached: the same error must get the
    # same verdict whether F ends above or below F_d.
    setpoint = max(abs(float(metrics.get("force_desired_final_N") or 0.0)), 1e-9)
    error = float(metrics["force_steady_mean_abs_error_N"])
    force_error = 100.0 * error / setpoint
    if (
        metrics.get("contact_loss_time_s") is not None
        or metrics.get("first_contact_time_s") is None
    ):
        failures.append("lost contact")
    if force_error > 100.0 * FORCE_ERROR_FRACTION:
        failures.append(f"force error {force_error:.3g} %")
    positions = metrics["position_max_abs_error_after_3s_m"]
    tangential = [
        value for axis, value in positions.items() if axis in _POSITION_AXES and value is not None
    ]
    tangential_mm = 1e3 * max(tangential) if tangential else None
    if tangential_mm is not None and tangential_mm > 1e3 * TANGENTIAL_ERROR_M:
        failures.append(f"path error {tangential_mm:.3g} mm")
    orientation = metrics.get("orientation_error_max_after_3s_deg")
    if orientation is not None and orientation > ORIENTATION_ERROR_DEG:
        failures.append(f"orientation error {orientation:.3g}°")
    if metrics.get("joint_limit_violations"):
        failures.append("joint limits")
    return Verdict(
        not failures, tuple(failures), force_error, tangential_mm, orientation_error_deg=orientation
    )


def _judge_last_half(metrics: dict[str, Any]) -> Verdict:
    """The long-horizon criteria on a completed run's metrics (module docstring)."""
    failures = []
    if (
        metrics.get("contact_loss_time_s") is not None
        or metrics.get("first_contact_time_s") is None
    ):
        failures.append("lost contact")
    force_error, tolerance = metrics["task_force_error_max_N"], metrics["task_force_tolerance_N"]
    if force_error > tolerance:
        failures.append(f"|F - F_d| {force_error:.3g} N > {tolerance:.3g} N (last half)")
    position = metrics.get("task_position_error_max_m")
    tangential_mm = None if position is None else 1e3 * float(position)
    if tangential_mm is not None and tangential_mm > 1e3 * TANGENTIAL_ERROR_M:
        failures.append(f"path error {tangential_mm:.3g} mm (last half)")
    orientation = metrics.get("task_orientation_error_max_deg")
    if orientation is not None and orientation > ORIENTATION_ERROR_DEG:
        failures.append(f"orientation error {orientation:.3g}° (last half)")
    drift = metrics.get("null_space_posture_drift_rad_per_min")
    drift_mrad = None if drift is None else 1e3 * float(drift)
    if drift is not None and drift > POSTURE_DRIFT_RAD_PER_MIN:
        failures.append(f"posture drift {drift_mrad:.3g} mrad/min")
    if metrics.get("joint_limit_violations"):
        failures.append("joint limits")
    return Verdict(
        not failures, tuple(failures), None, tangential_mm, force_error, drift_mrad,
        orientation, metrics.get("null_space_posture_drift_method") == "not measured",
    )  # fmt: skip


class AcceptanceTable(NamedTuple):
    """Verdicts of every (experiment, controller) pair.

    Attributes
    ----------
    controllers : the controllers, in column order.
    tables : one sweep table per experiment (rows in controller order).
    duration : the length of every run of a long-horizon acceptance [s] (its last half is
        judged), or None (each config's own duration).
    """

    controllers: tuple[str, ...]
    tables: tuple[SweepTable, ...]
    duration: float | None = None

    def verdicts(self) -> list[tuple[str, list[Verdict]]]:
        """(experiment name, one verdict per controller) per experiment."""
        long_horizon = self.duration is not None
        return [
            (table.sweep.name, [judge(result, long_horizon) for result in table.results])
            for table in self.tables
        ]

    @property
    def passed(self) -> bool:
        """Whether every run of every experiment passes."""
        return all(v.passed for _, verdicts in self.verdicts() for v in verdicts)

    def markdown(self) -> str:
        """One row per experiment: per controller ✓ with (force error %, path error mm) or ✗ why."""
        lines = markdown_table(
            ["experiment", *self.controllers],
            ([name, *map(verdict_cell, verdicts)] for name, verdicts in self.verdicts()),
        )
        passed = sum(v.passed for _, verdicts in self.verdicts() for v in verdicts)
        total = sum(len(verdicts) for _, verdicts in self.verdicts())
        lines.append("")
        if self.duration is None:
            legend = (
                "✓ force error % of F_d over the last 2 s / largest tangential error after 3 s "
                "in mm / largest orientation error after 3 s in degrees (rotation axes)"
            )
        else:
            legend = (
                f"{self.duration:g} s runs, judged from {self.duration / 2:g} s: ✓ max |F − F_d| "
                "in N / largest tangential error in mm / largest orientation error in degrees "
                "(rotation axes) / null-space posture drift in mrad/min (n > m)"
            )
        lines.append(f"{passed} of {total} runs pass ({legend}).")
        return "\n".join(lines)


def verdict_cell(verdict: Verdict) -> str:
    """A table cell: ✓ and the numbers (force / path / orientation / drift) or ✗ and why."""
    if verdict.force_error_max_N is not None:  # long horizon
        parts = [f"{verdict.force_error_max_N:.2g} N"]
        if verdict.tangential_error_mm is not None:
            parts.append(f"{verdict.tangential_error_mm:.2g} mm")
        if verdict.orientation_error_deg is not None:
            parts.append(f"{verdict.orientation_error_deg:.2g}°")
        if verdict.posture_drift_mrad_per_min is not None:
            parts.append(f"{verdict.posture_drift_mrad_per_min:.2g} mrad/min")
        elif verdict.posture_drift_unmeasured:
            parts.append("drift not measured")
        detail = " / ".join(parts)
    else:
        detail = short_detail(verdict)
    if verdict.passed:
        return f"✓ {detail}"
    return "✗ " + "; ".join(verdict.failures)


def short_detail(verdict: Verdict) -> str:
    """A short-horizon verdict's numbers: force error % / path error mm [/ orientation °]."""
    if verdict.force_error_percent is None or verdict.tangential_error_mm is None:
        return ""
    detail = f"{verdict.force_error_percent:.2g} % / {verdict.tangential_error_mm:.2g} mm"
    if verdict.orientation_error_deg is not None:
        detail += f" / {verdict.orientation_error_deg:.2g}°"
    return detail


def run_acceptance(
    config_paths: Sequence[Path],
    controllers: Sequence[str] = DEFAULT_CONTROLLERS,
    workers: int = 1,
    out_dir: Path | None = None,
    overrides: dict[str, Any] | None = None,
    progress: bool = True,
    executor: Executor | None = None,
    duration: float | None = None,
) -> AcceptanceTable:
    """Run every controller on every experiment and judge each run.

    Parameters
    ----------
    config_paths : experiment files.
    controllers : registered controller names (or labels of the configs' ``controllers``).
    workers : worker processes (when no ``executor`` is given).
    out_dir : where ``<experiment>/results.csv`` and the case directories go (None: memory).
    overrides : dotted keys applied to every run (e.g. a shorter duration).
    progress : a progress bar over every run.
    executor : where the runs go (a local pool of ``workers`` by default, or dask).
    duration : a long-horizon acceptance: every run lasts ``duration`` [s] and its last half
        is judged (module docstring); None judges each config's own run.
    """
    overrides = dict(overrides or {})
    if duration is not None:
        if not duration > 0:
            raise ValueError(f"duration must be > 0 s, got {duration}")
        overrides.update({"simulation.duration": duration, "task.window": duration / 2})
    sweeps = [
        Sweep(
            Path(path),
            grid={"controller.type": list(controllers)},
            overrides=overrides,
            name=Path(path).stem,
        )
        for path in config_paths
    ]
    out_dirs = [None if out_dir is None else Path(out_dir) / sweep.name for sweep in sweeps]
    tables = run_sweeps(
        sweeps, workers, out_dirs, progress, log_selection=None, label="acceptance",
        executor=executor,
    )  # fmt: skip
    return AcceptanceTable(tuple(controllers), tuple(tables), duration)
