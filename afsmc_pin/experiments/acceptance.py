"""Acceptance of arms × controllers: whether every controller does the task on every arm.

For each experiment file and each controller, one run (a sweep over ``controller.type``, in
worker processes) judged by :func:`judge`: it completes, keeps contact, holds the
force (mean |F − F_d| over the last 2 s ≤ 5 % of F_d at the end of the run), tracks the
path (tangential error after 3 s ≤ 5 mm) and keeps every joint inside its URDF range. The
result is a markdown table (one row per arm, one column per controller) and a CSV of every
run's metrics.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

from afsmc_pin.experiments.executor import Executor
from afsmc_pin.experiments.sweep import CaseResult, Sweep, SweepTable, run_sweeps

#: Mean |F − F_d| over the last 2 s, as a fraction of the final set-point F_d(end).
FORCE_ERROR_FRACTION = 0.05
#: Largest tangential position error after 3 s [m] (orientation rows are not counted).
TANGENTIAL_ERROR_M = 5e-3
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
    tangential_error_mm : largest tangential position error after 3 s [mm], or None.
    """

    passed: bool
    failures: tuple[str, ...]
    force_error_percent: float | None
    tangential_error_mm: float | None


def judge(result: CaseResult) -> Verdict:
    """Apply the acceptance criteria (module docstring) to one run's status and metrics."""
    metrics = result.metrics
    if result.status != "completed" or not metrics:
        reason = result.status if not result.message else f"{result.status}: {result.message}"
        return Verdict(False, (reason,), None, None)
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
    if metrics.get("joint_limit_violations"):
        failures.append("joint limits")
    return Verdict(not failures, tuple(failures), force_error, tangential_mm)


class AcceptanceTable(NamedTuple):
    """Verdicts of every (experiment, controller) pair.

    Attributes
    ----------
    controllers : the controllers, in column order.
    tables : one sweep table per experiment (rows in controller order).
    """

    controllers: tuple[str, ...]
    tables: tuple[SweepTable, ...]

    def verdicts(self) -> list[tuple[str, list[Verdict]]]:
        """(experiment name, one verdict per controller) per experiment."""
        return [
            (table.sweep.name, [judge(result) for result in table.results]) for table in self.tables
        ]

    @property
    def passed(self) -> bool:
        """Whether every run of every experiment passes."""
        return all(v.passed for _, verdicts in self.verdicts() for v in verdicts)

    def markdown(self) -> str:
        """One row per experiment: per controller ✓ with (force error %, path error mm) or ✗ why."""
        header = "| experiment | " + " | ".join(self.controllers) + " |"
        lines = [header, "| --- |" + " --- |" * len(self.controllers)]
        for name, verdicts in self.verdicts():
            cells = [_cell(verdict) for verdict in verdicts]
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
        passed = sum(v.passed for _, verdicts in self.verdicts() for v in verdicts)
        total = sum(len(verdicts) for _, verdicts in self.verdicts())
        lines.append("")
        lines.append(
            f"{passed} of {total} runs pass (✓ force error % of F_d over the last 2 s / "
            "largest tangential error after 3 s in mm)."
        )
        return "\n".join(lines)


def _cell(verdict: Verdict) -> str:
    detail = (
        f"{verdict.force_error_percent:.2g} % / {verdict.tangential_error_mm:.2g} mm"
        if verdict.force_error_percent is not None and verdict.tangential_error_mm is not None
        else ""
    )
    if verdict.passed:
        return f"✓ {detail}"
    return "✗ " + "; ".join(verdict.failures)


def run_acceptance(
    config_paths: Sequence[Path],
    controllers: Sequence[str] = DEFAULT_CONTROLLERS,
    workers: int = 1,
    out_dir: Path | None = None,
    overrides: dict[str, Any] | None = None,
    progress: bool = True,
    executor: Executor | None = None,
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
    """
    sweeps = [
        Sweep(
            Path(path),
            grid={"controller.type": list(controllers)},
            overrides=dict(overrides or {}),
            name=Path(path).stem,
        )
        for path in config_paths
    ]
    out_dirs = [None if out_dir is None else Path(out_dir) / sweep.name for sweep in sweeps]
    tables = run_sweeps(
        sweeps, workers, out_dirs, progress, log_selection=None, label="acceptance",
        executor=executor,
    )  # fmt: skip
    return AcceptanceTable(tuple(controllers), tuple(tables))
