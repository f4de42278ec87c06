"""One case of a study: build and simulate it in a worker, its result, what of its log is kept.

:func:`run_case` runs in a worker process (plain data in, a :class:`CaseResult` out); a case
whose experiment cannot be built is a result with status ``error``, not an exception.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import yaml

from afsmc_pin.exceptions import AfsmcError
from afsmc_pin.experiments.config import parse_config
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.experiments.runs.run import resolved_config, simulate_experiment
from afsmc_pin.experiments.studies.sweep import SweepCase
from afsmc_pin.output_files import (
    atomic_directory,
    atomic_write_text,
)
from afsmc_pin.simulation.log import save_log

#: Status of a case whose experiment could not be built (the message says why).
STATUS_ERROR = "error"


#: Extra metrics computed in the worker from a case's full log: (arrays, meta) -> {name: value}.
MetricsFunction = Callable[[dict[str, np.ndarray], dict[str, Any]], dict[str, Any]]


class LogSelection(NamedTuple):
    """Which part of each case's log :func:`run_sweep` writes to ``log.npz``.

    Attributes
    ----------
    fields : log fields to keep (None: all of them).
    every : keep one control step in ``every`` (the first and the last are always kept).
    """

    fields: tuple[str, ...] | None = None
    every: int = 1

    def apply(self, arrays: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Select the fields and rows of a log."""
        names = list(arrays) if self.fields is None else [k for k in self.fields if k in arrays]
        rows = len(arrays["t"]) if "t" in arrays else 0
        index = np.unique(np.r_[np.arange(0, rows, max(self.every, 1)), max(rows - 1, 0)])
        return {name: arrays[name][index] if rows else arrays[name] for name in names}


#: Every field and every row.
FULL_LOG = LogSelection()


class CaseResult(NamedTuple):
    """The outcome of one case.

    Attributes
    ----------
    case : the case.
    status : ``completed``, ``contact_lost``, ``diverged`` or ``error`` (not built).
    message : why the case did not complete (empty if it did).
    metrics : the run's metrics (empty for ``error``).
    out_dir : the case's results directory, or None.
    """

    case: SweepCase
    status: str
    message: str
    metrics: dict[str, Any]
    out_dir: Path | None


def kernel_family(data: dict[str, Any]) -> str:
    """What decides the compiled kernels a case config needs (its :attr:`Task.kernels`).

    The controller, the plant and its integrator, the contact law, the surface and an
    online estimator; parameters (gains, stiffness, masses) change no kernel.
    """

    def kind(section: Any, key: str = "type") -> Any:
        return section.get(key) if isinstance(section, dict) else None

    environment = data.get("environment") or {}
    simulation = data.get("simulation") or {}
    return repr(
        (
            kind(data.get("controller")),
            kind(simulation, "plant"),
            kind(simulation, "integrator"),
            kind(environment.get("contact")) if isinstance(environment, dict) else None,
            kind(environment.get("surface")) if isinstance(environment, dict) else None,
            kind((data.get("estimates") or {}).get("online")),
        )
    )


def run_case(
    data: dict[str, Any],
    base_dir: Path,
    case: SweepCase,
    out_dir: Path | None,
    log_selection: LogSelection | None,
    extra_metrics: MetricsFunction | None,
) -> CaseResult:
    """Build and simulate one case; write its results into ``out_dir`` if given.

    Runs in a worker process, so every argument is plain data or a module-level function.

    Parameters
    ----------
    data : the case's config mapping.
    base_dir : directory relative paths in the config are resolved against.
    case : the case (its index names the results directory).
    out_dir : the case's results directory (metrics.json, config.yaml, log.npz) or None.
    log_selection : the part of the log to write (None: no log file).
    extra_metrics : more metrics from the full log, merged into the case's metrics.
    """
    try:
        experiment = build_experiment(parse_config(data), base_dir)
    except AfsmcError as error:
        return CaseResult(case, STATUS_ERROR, str(error), {}, None)
    result = simulate_experiment(experiment, out_dir=None, plots=False)
    metrics = dict(result.metrics)
    if extra_metrics is not None and result.arrays:
        metrics.update(extra_metrics(result.arrays, result.meta))
    if out_dir is not None:
        # Written into a temporary directory, then renamed: a killed case leaves no half.
        with atomic_directory(out_dir) as temporary:
            atomic_write_text(temporary / "metrics.json", json.dumps(metrics, indent=2) + "\n")
            atomic_write_text(
                temporary / "config.yaml",
                yaml.safe_dump(resolved_config(experiment), sort_keys=False, allow_unicode=True),
            )
            if log_selection is not None and result.arrays:
                save_log(temporary / "log.npz", log_selection.apply(result.arrays), result.meta)
    return CaseResult(case, result.status, result.message, metrics, out_dir)


def status_counts(results: Iterable[CaseResult]) -> dict[str, int]:
    """How many cases ended with each status."""
    counts: dict[str, int] = {}
    for result in results:
        counts[result.status] = counts.get(result.status, 0) + 1
    return counts
