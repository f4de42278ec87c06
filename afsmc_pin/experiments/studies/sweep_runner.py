"""Running sweeps on an executor: distinct cases once, longest first, journaled as they finish.

A study killed at any point keeps every finished case (``results.jsonl``, ``results.csv``)
and ``--resume`` runs only the others (:func:`check_resumable` says where it may).
"""

from __future__ import annotations

import shutil
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from tqdm import tqdm

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import ExperimentConfig
from afsmc_pin.experiments.executors.executor import Executor, Task, checked_workers, make_executor
from afsmc_pin.experiments.safe_yaml import read_yaml
from afsmc_pin.experiments.studies.journal import JOURNAL_NAME, Journal, task_key
from afsmc_pin.experiments.studies.sweep import Sweep, SweepCase
from afsmc_pin.experiments.studies.sweep_case import (
    FULL_LOG,
    CaseResult,
    LogSelection,
    MetricsFunction,
    kernel_family,
    run_case,
)
from afsmc_pin.experiments.studies.sweep_table import SweepTable
from afsmc_pin.output_files import (
    LOCK_NAME,
    TEMPORARY_SUFFIX,
    atomic_directory,
    atomic_write_text,
    remove_stale_temporaries,
)


def run_sweep(
    sweep: Sweep,
    workers: int = 1,
    out_dir: Path | None = None,
    progress: bool = True,
    log_selection: LogSelection | None = FULL_LOG,
    extra_metrics: MetricsFunction | None = None,
    executor: Executor | None = None,
    resume: bool = False,
) -> SweepTable:
    """Run every case of a sweep and collect the results.

    Parameters
    ----------
    sweep : the sweep.
    workers : worker processes (1: run in this process); ignored if ``executor`` is given.
    out_dir : results directory: ``sweep.yaml``, ``results.jsonl`` (the journal),
        ``results.csv`` and one ``case_NNN/`` per case (metrics.json, config.yaml, log.npz);
        None keeps results in memory only.
    progress : show a progress bar over the cases (stderr).
    log_selection : the part of each log to write (None: no log files).
    extra_metrics : module-level function adding metrics from each case's full log.
    executor : where the cases run (default: :func:`make_executor` of ``workers``).
    resume : reuse the cases ``out_dir``'s journal holds (same config); run the others.

    Returns
    -------
    The results table, ordered by case whatever order the cases finished in.
    """
    (table,) = run_sweeps(
        [sweep],
        workers,
        [out_dir],
        progress,
        log_selection,
        extra_metrics,
        sweep.name,
        executor=executor,
        resume=resume,
    )
    return table


#: Shortest interval between two rewrites of a study's ``results.csv`` while it runs [s].
CSV_REWRITE_PERIOD = 1.0


def run_sweeps(
    sweeps: Sequence[Sweep],
    workers: int = 1,
    out_dirs: Sequence[Path | None] | None = None,
    progress: bool = True,
    log_selection: LogSelection | None = FULL_LOG,
    extra_metrics: MetricsFunction | None = None,
    label: str = "sweeps",
    executor: Executor | None = None,
    resume: bool = False,
    case_dirs: Sequence[Path | None] | None = None,
    failed: Callable[[CaseResult], bool] | None = None,
) -> list[SweepTable]:
    """Run the cases of several sweeps on one executor, writing results as cases finish.

    A case whose config is the same as an earlier one's (in this or another sweep) is run
    once; its results directory is copied. The cases are started longest first (by
    simulated plant steps), so the workers finish together. Each finished case is appended
    to its sweep's journal (``results.jsonl``) at once, and ``results.csv`` is rewritten
    atomically at most every :data:`CSV_REWRITE_PERIOD` and at the end, so a study killed
    at any point keeps every finished case and ``resume`` runs only the others.

    Parameters
    ----------
    sweeps : the sweeps.
    workers : worker processes (1: run in this process); ignored if ``executor`` is given.
    out_dirs : one results directory per sweep (see :func:`run_sweep`), or None entries.
    progress : one progress bar over every distinct case (stderr): done, failures, time left.
    log_selection, extra_metrics : as for :func:`run_sweep`.
    label : the progress bar's label.
    executor : where the cases run (default: :func:`make_executor` of ``workers``).
    resume : reuse the finished cases of each results directory's journal.
    case_dirs : where each sweep's ``case_NNN/`` directories go (default: its out_dir);
        None entries write no case directories.
    failed : which results the progress bar counts as failures (default: not completed).

    Returns
    -------
    One results table per sweep, in the order of ``sweeps``.
    """
    checked_workers(workers)
    out_dirs = list(out_dirs) if out_dirs is not None else [None] * len(sweeps)
    if len(out_dirs) != len(sweeps):
        raise ValueError(f"{len(out_dirs)} output directories for {len(sweeps)} sweeps")
    case_roots = list(case_dirs) if case_dirs is not None else out_dirs
    failed = failed if failed is not None else (lambda result: result.status != "completed")
    for directory in [*out_dirs, *case_roots]:
        if directory is not None:  # a killed study's temporaries, where this process holds the lock
            remove_stale_temporaries(directory)
    journals: list[Journal | None] = []
    for sweep, out_dir in zip(sweeps, out_dirs, strict=True):
        if out_dir is None:
            journals.append(None)
            continue
        if resume:
            check_resumable(Path(out_dir), sweep)
        journals.append(Journal(Path(out_dir) / JOURNAL_NAME, resume))
        atomic_write_text(Path(out_dir) / "sweep.yaml", sweep.to_yaml())
    # Every (sweep, case) slot, and the distinct jobs they map to.
    slots: list[tuple[int, SweepCase, Path | None, str]] = []
    jobs: dict[str, tuple[Any, ...]] = {}
    costs: dict[str, float] = {}
    done: dict[str, CaseResult] = {}
    results: list[dict[int, CaseResult]] = [{} for _ in sweeps]
    for number, (sweep, root) in enumerate(zip(sweeps, case_roots, strict=True)):
        journal = journals[number]
        for case in sweep.expand():
            data = sweep.case_data(case)
            case_dir = None if root is None else Path(root) / case.directory
            key = task_key([data, str(sweep.base_dir)])
            slots.append((number, case, case_dir, key))
            record = journal.done(str(case.index), key) if journal is not None else None
            if record is not None:
                result = _result_from_record(case, record)
                results[number][case.index] = result
                done.setdefault(key, result)
            elif key not in jobs or (jobs[key][3] is None and case_dir is not None):
                jobs[key] = (data, sweep.base_dir, case, case_dir, log_selection, extra_metrics)
                costs[key] = _plant_steps(sweep.case_config(case))
    # A job another sweep already finished (a resumed reproduction) is not run again.
    order = sorted((key for key in jobs if key not in done), key=lambda key: -costs[key])
    waiting: dict[str, list[tuple[int, SweepCase, Path | None]]] = {}
    for number, case, case_dir, key in slots:
        if case.index not in results[number]:
            waiting.setdefault(key, []).append((number, case, case_dir))
    last_csv = [0.0] * len(sweeps)

    def finish(key: str, result: CaseResult) -> None:
        """Give a finished job's result to every slot waiting for it; journal it."""
        for number, case, case_dir in waiting.pop(key, []):
            if case_dir is not None and result.out_dir is not None and result.out_dir != case_dir:
                with atomic_directory(case_dir) as temporary:
                    shutil.copytree(result.out_dir, temporary, dirs_exist_ok=True)
            slot_result = result._replace(case=case, out_dir=case_dir or result.out_dir)
            results[number][case.index] = slot_result
            journal = journals[number]
            if journal is not None:
                journal.append(str(case.index), key, _record(slot_result))
                if time.monotonic() - last_csv[number] >= CSV_REWRITE_PERIOD:
                    _write_table(sweeps[number], results[number], out_dirs[number])
                    last_csv[number] = time.monotonic()

    for key in [key for key in waiting if key in done]:
        finish(key, done[key])
    previously = sum(len(found) for found in results)
    bar = tqdm(total=len(order), desc=label, unit="case", file=sys.stderr, disable=not progress)
    failures = 0
    own_executor = executor is None
    if executor is None:
        executor = make_executor(min(workers, max(len(order), 1)))
    try:
        tasks = [Task(run_case, jobs[key], kernel_family(jobs[key][0])) for key in order]
        for position, result in executor.run(tasks):
            finish(order[position], result)
            failures += bool(failed(result))
            bar.set_postfix_str(
                f"{failures} failed" + (f", {previously} done earlier" if previously else ""),
                refresh=False,
            )
            bar.update(1)
    finally:
        bar.close()
        if own_executor:
            executor.close()
        for sweep, found, out_dir, journal in zip(sweeps, results, out_dirs, journals, strict=True):
            if journal is not None:
                journal.close()
                _write_table(sweep, found, out_dir)
    return [
        SweepTable(sweep, tuple(found[index] for index in sorted(found)))
        for sweep, found in zip(sweeps, results, strict=True)
    ]


def check_resumable(out_dir: Path, sweep: Sweep) -> None:
    """Whether ``--resume`` may continue in ``out_dir``: it holds this sweep's results or none.

    A directory of other files (no journal), or the results of a sweep of another name, is
    refused: resuming there would mix this study's files into someone else's.

    Raises
    ------
    ConfigError
        Naming ``--resume``, the directory and what it holds.
    """
    if not out_dir.is_dir():
        return
    found = [
        entry.name
        for entry in out_dir.iterdir()
        if entry.name != LOCK_NAME and not entry.name.endswith(TEMPORARY_SUFFIX)
    ]
    if not found:
        return  # nothing written yet: the study starts
    if JOURNAL_NAME not in found:
        raise ConfigError(
            "--resume",
            f"'{out_dir}' holds {len(found)} file(s) but no study journal ({JOURNAL_NAME}): it "
            f"is not an interrupted run of '{sweep.name}' (give that study's --out, or drop "
            "--resume)",
        )
    spec = out_dir / "sweep.yaml"
    if not spec.is_file():
        return  # killed between its journal and its sweep.yaml: the journal decides
    try:
        written = read_yaml(spec).get("name")
    except ConfigError:
        written = None
    if written != sweep.name:
        other = (
            f"'{written}'" if isinstance(written, str) and len(written) <= 100 else "another study"
        )
        raise ConfigError(
            "--resume",
            f"'{out_dir}' holds the results of {other}, not of '{sweep.name}' (give this "
            "study's --out, or drop --resume)",
        )


def _write_table(sweep: Sweep, found: Mapping[int, CaseResult], out_dir: Path | None) -> None:
    """Rewrite ``results.csv`` with the cases finished so far (atomically)."""
    if out_dir is not None:
        table = SweepTable(sweep, tuple(found[index] for index in sorted(found)))
        table.write_csv(Path(out_dir) / "results.csv")


def _record(result: CaseResult) -> dict[str, Any]:
    """A result as a journal record (the case itself is the record's id)."""
    out_dir = None if result.out_dir is None else str(result.out_dir)
    return {
        "status": result.status,
        "message": result.message,
        "metrics": result.metrics,
        "out_dir": out_dir,
    }


def _result_from_record(case: SweepCase, record: Mapping[str, Any]) -> CaseResult:
    out_dir = record.get("out_dir")
    return CaseResult(
        case,
        str(record["status"]),
        str(record.get("message", "")),
        dict(record.get("metrics") or {}),
        None if out_dir is None else Path(out_dir),
    )


def _plant_steps(config: ExperimentConfig) -> float:
    """Plant steps of a run: the cost used to start the longest cases first."""
    return config.simulation.duration / config.simulation.step
