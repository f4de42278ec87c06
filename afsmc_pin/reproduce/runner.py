"""Run the paper's experiments: every sweep of section 4 in one pool of worker processes."""

from __future__ import annotations

import time
from collections.abc import Sequence
from pathlib import Path

from afsmc_pin.experiments.executors.executor import Executor
from afsmc_pin.experiments.studies.sweep_case import LogSelection
from afsmc_pin.experiments.studies.sweep_runner import run_sweeps
from afsmc_pin.reproduce.paper_experiments import (
    FULL,
    PAPER_CONFIG_DIR,
    PAPER_EXPERIMENTS,
    PaperExperiment,
    RunMode,
    load_sweep,
)
from afsmc_pin.reproduce.paper_metrics import paper_metrics
from afsmc_pin.reproduce.results import Reproduction

#: Log fields the figures draw.
FIGURE_FIELDS = ("t", "q", "v", "tau", "x", "x_d", "F", "F_d", "in_contact")
#: The figures' sample period [s] (the logs are thinned to it).
FIGURE_SAMPLE_PERIOD = 2e-3
#: The paper configs' control period [s] (the files' default).
PAPER_CONTROL_PERIOD = 2e-4


def figure_log_selection(mode: RunMode) -> LogSelection:
    """The part of each log kept for the figures: a few fields, one sample per 2 ms."""
    period = mode.period if mode.period is not None else PAPER_CONTROL_PERIOD
    return LogSelection(FIGURE_FIELDS, max(1, round(FIGURE_SAMPLE_PERIOD / period)))


def run_reproduction(
    out_dir: Path,
    mode: RunMode = FULL,
    workers: int = 1,
    progress: bool = True,
    config_dir: Path = PAPER_CONFIG_DIR,
    experiments: Sequence[PaperExperiment] = PAPER_EXPERIMENTS,
    executor: Executor | None = None,
    resume: bool = False,
) -> Reproduction:
    """Run the experiments whose files exist in ``config_dir``; results under ``out_dir/runs``.

    An experiment whose file is missing (Fig. 10 before the SMC baselines exist) is skipped
    and named in :attr:`Reproduction.skipped`. Identical cases across experiments (the
    exact-model case appears in Figs. 4, 6, 7 and 9) run once. ``executor`` says where
    the runs go (default: ``workers`` local processes, see
    :func:`~afsmc_pin.experiments.executors.executor.make_executor`); with ``resume`` the runs an
    interrupted reproduction journaled in ``out_dir/runs`` are kept.
    """
    present = [e for e in experiments if (Path(config_dir) / e.sweep_file).is_file()]
    skipped = {
        e.key: f"{e.sweep_file} not found in {config_dir}" for e in experiments if e not in present
    }
    sweeps = [load_sweep(e, mode, config_dir) for e in present]
    runs_dir = Path(out_dir) / "runs"
    start = time.perf_counter()
    tables = run_sweeps(
        sweeps,
        workers,
        [runs_dir / e.key for e in present],
        progress,
        figure_log_selection(mode),
        paper_metrics,
        label=f"reproduce ({mode.name})",
        executor=executor,
        resume=resume,
    )
    wall_time = time.perf_counter() - start
    return Reproduction(
        mode, {e.key: table for e, table in zip(present, tables, strict=True)}, wall_time, skipped
    )
