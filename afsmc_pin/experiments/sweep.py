"""Sweeps: one experiment run many times with config keys changed, in parallel worker processes.

A sweep file is a YAML mapping (every key is checked; an unknown key is an error)::

    name: fig6_stiffness                 # results directory name (default: the file's stem)
    description: k̂ from 0.5k to 2k
    base: nominal.yaml                   # the experiment file, relative to this file
    overrides:                           # applied to every case (dotted keys)
      simulation.duration: 10.0
    cases:                               # an explicit list of cases (optional)
      - {controller.K_P0: 100, controller.K_I0: 100}
      - {controller.K_P0: 150, controller.K_I0: 100}
    grid:                                # a cartesian product (optional)
      estimates.stiffness_scale: [0.5, 1.0, 1.5, 2.0]
      sensing.force_rate: [model, filtered_derivative]

The cases are every entry of ``cases`` (one empty case if there is none) combined with every
point of ``grid`` (product in the order the keys are written, the last key varying fastest).
A key may name a whole section (``controller: {type: smc1, ...}``) to replace it. Each case's
config is validated before anything runs, so a misspelled key stops the sweep at once.

:func:`run_sweep` runs the cases (results ordered by case, whatever the order they finish in)
and collects a :class:`SweepTable`: one row per case with its overrides, its status and its
metrics. A case that diverges or loses contact is a row with that status, not an error.
"""

from __future__ import annotations

import copy
import csv
import itertools
import json
import math
import shutil
import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, NamedTuple, TextIO

import numpy as np
import pydantic
import yaml
from tqdm import tqdm

from afsmc_pin.controllers.controller import CONTROLLERS
from afsmc_pin.exceptions import AfsmcError, ConfigError
from afsmc_pin.experiments.build import build_experiment, controller_section
from afsmc_pin.experiments.config import (
    ExperimentConfig,
    check_output_name,
    parse_config,
    parse_override,
    read_yaml,
    set_dotted,
)
from afsmc_pin.experiments.executor import Executor, Task, checked_workers, make_executor
from afsmc_pin.experiments.journal import JOURNAL_NAME, Journal, task_key
from afsmc_pin.experiments.run import resolved_config, simulate_experiment
from afsmc_pin.output_files import (
    LOCK_NAME,
    TEMPORARY_SUFFIX,
    atomic_directory,
    atomic_write,
    atomic_write_text,
    remove_stale_temporaries,
)
from afsmc_pin.shipped import find_config
from afsmc_pin.simulation.log import save_log
from afsmc_pin.validation import StrictModel, validate

#: Status of a case whose experiment could not be built (the message says why).
STATUS_ERROR = "error"
#: Most cases of a sweep (explicit cases × grid points), counted before any is made.
MAX_CASES = 100_000

#: Extra metrics computed in the worker from a case's full log: (arrays, meta) -> {name: value}.
MetricsFunction = Callable[[dict[str, np.ndarray], dict[str, Any]], dict[str, Any]]


class SweepFile(StrictModel):
    """Schema of a sweep YAML file (see the module docstring)."""

    name: str | None = None
    description: str = ""
    base: str
    overrides: dict[str, Any] = {}
    grid: dict[str, list[Any]] = {}
    cases: list[dict[str, Any]] = []

    @pydantic.field_validator("grid")
    @classmethod
    def _non_empty_axes(cls, grid: dict[str, list[Any]]) -> dict[str, list[Any]]:
        for key, values in grid.items():
            if not values:
                raise ValueError(f"grid key '{key}' has no values")
        return grid

    @pydantic.field_validator("name")
    @classmethod
    def _safe_name(cls, value: str | None) -> str | None:
        return None if value is None else check_output_name(value)


@dataclass(frozen=True)
class SweepCase:
    """One case of a sweep.

    Attributes
    ----------
    index : position in the sweep (0-based); results are ordered by it.
    overrides : the dotted keys this case sets on top of the sweep's common overrides.
    """

    index: int
    overrides: dict[str, Any]

    @property
    def label(self) -> str:
        """``key=value, key=value`` (``base`` for a case that changes nothing)."""
        if not self.overrides:
            return "base"
        return ", ".join(f"{key}={_short(value)}" for key, value in self.overrides.items())

    @property
    def directory(self) -> str:
        """Name of the case's results directory inside the sweep's: ``case_000``..."""
        return f"case_{self.index:03d}"


@dataclass(frozen=True)
class Sweep:
    """An experiment file and the cases to run it with.

    Parameters
    ----------
    base_config_path : the experiment YAML file every case starts from.
    grid : dotted key -> values; every combination is a case (product, last key fastest).
    cases : explicit cases, each a mapping of dotted keys to values; combined with the grid.
    overrides : dotted key -> value applied to every case (before the case's own).
    name : results directory name.
    description : one line saying what the sweep studies.

    Raises
    ------
    ConfigError
        If the base file is missing or malformed, or any case's config is invalid (the key
        is prefixed with the case, e.g. ``case 3: controller.K_P0``).
    """

    base_config_path: Path
    grid: Mapping[str, Sequence[Any]] = field(default_factory=dict)
    cases: Sequence[Mapping[str, Any]] = ()
    overrides: Mapping[str, Any] = field(default_factory=dict)
    name: str = "sweep"
    description: str = ""

    def __post_init__(self) -> None:
        # Own copies: the caller's mappings may change after the sweep is made.
        object.__setattr__(self, "base_config_path", Path(self.base_config_path).resolve())
        object.__setattr__(self, "grid", {k: list(v) for k, v in dict(self.grid).items()})
        object.__setattr__(self, "cases", [dict(case) for case in self.cases])
        object.__setattr__(self, "overrides", copy.deepcopy(dict(self.overrides)))
        for key, values in self.grid.items():
            if not values:
                raise ConfigError(f"grid.{key}", "has no values")
        count = max(len(self.cases), 1) * math.prod(len(values) for values in self.grid.values())
        if count > MAX_CASES:
            raise ConfigError(
                "sweep", f"has {count} cases (cases × grid points): at most {MAX_CASES} run"
            )
        try:
            check_output_name(self.name)  # the results directory runs/sweeps/NAME stays inside
        except ValueError as error:
            raise ConfigError("sweep.name", str(error)) from None
        self._base_data()  # a missing base file fails here, not in a worker
        for case in self.expand():
            self.case_config(case)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_yaml(cls, path: str | Path, extra_overrides: Sequence[str] = ()) -> Sweep:
        """Load a sweep file; ``extra_overrides`` (``dotted.key=value``) apply to every case.

        The extra overrides come after the file's ``overrides`` and before each case's own,
        so a case still sets what it sweeps.
        """
        path = find_config(path)
        spec = validate(SweepFile, read_yaml(path), "sweep")
        overrides = dict(spec.overrides)
        overrides.update(parse_override(text) for text in extra_overrides)
        base = Path(spec.base).expanduser()
        base = base if base.is_absolute() else path.resolve().parent / base
        if not base.is_file():
            raise ConfigError(
                "sweep.base", f"file '{spec.base}' does not exist (looked for '{base}')"
            )
        return cls(
            base,
            grid=spec.grid,
            cases=spec.cases,
            overrides=overrides,
            name=spec.name or path.stem,
            description=spec.description,
        )

    def with_overrides(self, overrides: Mapping[str, Any]) -> Sweep:
        """Return the same sweep with more common overrides (applied after the existing ones)."""
        merged = {**self.overrides, **overrides}
        return Sweep(
            self.base_config_path, self.grid, self.cases, merged, self.name, self.description
        )

    # ------------------------------------------------------------------ cases
    def expand(self) -> list[SweepCase]:
        """Every case, in order: each explicit case combined with every grid point."""
        keys = list(self.grid)
        products = itertools.product(*self.grid.values())
        points = [dict(zip(keys, values, strict=True)) for values in products]
        explicit = self.cases or [{}]
        combined = [{**case, **point} for case in explicit for point in points]
        return [SweepCase(index, overrides) for index, overrides in enumerate(combined)]

    def case_data(self, case: SweepCase) -> dict[str, Any]:
        """Return the case's config mapping: base file, common overrides, then the case's own."""
        data = self._base_data()
        for key, value in itertools.chain(self.overrides.items(), case.overrides.items()):
            _set(data, key, value)
        return data

    def case_config(self, case: SweepCase) -> ExperimentConfig:
        """Validate the case's config and its controller's parameters; an error names the case."""
        try:
            config = parse_config(self.case_data(case))
            section = controller_section(config)
            controller_class = CONTROLLERS.get(str(section.pop("type")), "controller.type")
            validate(controller_class.Params, section, "controller")
            return config
        except ConfigError as error:
            key = f"case {case.index} ({case.label}): {error.key}"
            raise ConfigError(key, error.message) from None

    def _base_data(self) -> dict[str, Any]:
        return copy.deepcopy(self._base_file_data)

    @cached_property
    def _base_file_data(self) -> dict[str, Any]:
        """The base file, read once (a Monte Carlo study has thousands of cases)."""
        return read_yaml(self.base_config_path)

    @property
    def base_dir(self) -> Path:
        """Directory relative paths in the base file are resolved against."""
        return self.base_config_path.parent

    def to_yaml(self) -> str:
        """Write the sweep as a sweep file (base path absolute)."""
        data = {
            "name": self.name,
            "description": self.description,
            "base": str(self.base_config_path),
            "overrides": self.overrides,
            "grid": self.grid,
            "cases": self.cases,
        }
        return yaml.safe_dump(data, sort_keys=False, allow_unicode=True)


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


@dataclass(frozen=True)
class SweepTable:
    """The results of a sweep, one row per case in case order.

    Attributes
    ----------
    sweep : the sweep that was run.
    results : one :class:`CaseResult` per case, ordered by case index.
    """

    sweep: Sweep
    results: tuple[CaseResult, ...]

    @property
    def override_keys(self) -> list[str]:
        """The dotted keys the cases set, in first-seen order."""
        keys: dict[str, None] = {}
        for result in self.results:
            keys.update(dict.fromkeys(result.case.overrides))
        return list(keys)

    def rows(self) -> list[dict[str, Any]]:
        """Flat rows: ``case``, the overrides, ``status``, ``message``, then every metric.

        A list metric becomes ``name[1]``, ``name[2]``... (1-based, as τ1, τ2), a mapping
        ``name.key``.
        """
        keys = self.override_keys
        rows = []
        for result in self.results:
            row: dict[str, Any] = {"case": result.case.index}
            row.update({key: result.case.overrides.get(key) for key in keys})
            row["status"] = result.status
            row["message"] = result.message
            row.update(flatten_metrics(result.metrics))
            rows.append(row)
        return rows

    @property
    def columns(self) -> list[str]:
        """Column names, in order (the union over the rows)."""
        columns: dict[str, None] = {}
        for row in self.rows():
            columns.update(dict.fromkeys(row))
        return list(columns)

    def column(self, name: str) -> list[Any]:
        """One column, in case order (None where a row lacks it)."""
        if name not in self.columns:
            raise KeyError(f"no column '{name}' (columns: {', '.join(self.columns)})")
        return [row.get(name) for row in self.rows()]

    def write_csv(self, path: Path) -> Path:
        """Write the table as CSV atomically (a missing value is an empty cell); return it."""
        columns = self.columns
        rows = self.rows()

        def write(stream: TextIO) -> None:
            writer = csv.DictWriter(stream, columns)
            writer.writeheader()
            for row in rows:
                writer.writerow({key: csv_cell(row.get(key)) for key in columns})

        return atomic_write(Path(path), write)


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


def status_counts(results: Iterable[CaseResult]) -> dict[str, int]:
    """How many cases ended with each status."""
    counts: dict[str, int] = {}
    for result in results:
        counts[result.status] = counts.get(result.status, 0) + 1
    return counts


# ---------------------------------------------------------------------- helpers
def _set(data: dict[str, Any], key: str, value: Any) -> None:
    if not isinstance(key, str) or not key or any(not part for part in key.split(".")):
        raise ConfigError("sweep", f"'{key}' is not a dotted config key")
    set_dotted(data, key, copy.deepcopy(value))


def _plant_steps(config: ExperimentConfig) -> float:
    """Plant steps of a run: the cost used to start the longest cases first."""
    return config.simulation.duration / config.simulation.step


def flatten_metrics(metrics: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Flat metric columns: a list gives ``name[1]``, ``name[2]``..., a mapping ``name.key``."""
    flat: dict[str, Any] = {}
    for key, value in metrics.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(flatten_metrics(value, name + "."))
        elif isinstance(value, (list, tuple)):
            for i, item in enumerate(value, start=1):
                flat[f"{name}[{i}]"] = item
        else:
            flat[name] = value
    return flat


def csv_cell(value: Any) -> Any:
    """A metric value as a CSV cell: empty for None/NaN, JSON for a list or mapping."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, (dict, list)):
        return json.dumps(value)
    return value


def _short(value: Any) -> str:
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k}: {_short(v)}" for k, v in value.items()) + "}"
    return f"{value:g}" if isinstance(value, float) else str(value)
