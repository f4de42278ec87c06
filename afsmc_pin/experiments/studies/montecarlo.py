"""Monte Carlo studies: an experiment run over draws of its uncertain parameters.

A study file is a YAML mapping (every key is checked; an unknown key is an error)::

    name: paper_robustness           # results directory name (default: the file's stem)
    description: k, wall, masses, lengths and force noise uncertain
    base: ../paper/nominal.yaml      # the experiment file, relative to this file
    samples: 500                     # default number of samples (--samples overrides)
    seed: 2026                       # draws of sample i depend on (seed, i) only
    controllers: [afsmc, smc2, ideal]  # each runs on the same draws (default: the base's)
    overrides: {simulation.duration: 5.0}   # applied to every run
    parameters:                      # dotted key -> distribution (see distributions.py)
      environment.contact.stiffness: {distribution: lognormal, median: 1.0e4, sigma: 0.5}
    criteria:                        # a sample succeeds when it meets them all
      - status == completed
      - force_steady_mean_abs_error_N <= 0.5
    metrics: [force_overshoot_percent]   # summarised and plotted (default: the criteria's)
    seed_per_sample: true            # each sample gets its own config ``seed`` (sensor noise)
    worst_cases: 5                   # per controller, in the report

Sample i draws its values from one generator seeded with ``SeedSequence(seed,
spawn_key=(i,))`` (the i-th child of ``SeedSequence(seed).spawn``), parameters in the order
the file lists them: the draws do not depend on the number of samples or of workers, nor on
which samples a resumed study still has to run. Every parameter key must exist in the base
config (defaults included), every criterion must name a metric the runs report, and every
sample's config is validated (:meth:`MonteCarloStudy.from_yaml`) and its experiment built
(:func:`check_samples`, on the study's executor), all before anything runs. A study has at
most :data:`MAX_SAMPLES` samples.

The study runs as a sweep (one case per sample and controller, case = sample·C + c) on the
study executor, so it shares the sweep's journal, ``--resume`` and cluster execution.
"""

from __future__ import annotations

import copy
import json
import math
import shlex
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
import pydantic
import yaml
from tqdm import tqdm

from afsmc_pin.exceptions import AfsmcError, ConfigError
from afsmc_pin.experiments.config import check_output_name, parse_config, set_dotted
from afsmc_pin.experiments.executors.executor import Executor, Task
from afsmc_pin.experiments.executors.serial import SerialExecutor
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.experiments.safe_yaml import read_yaml
from afsmc_pin.experiments.studies.compare import check_labels
from afsmc_pin.experiments.studies.criteria import Criterion, check_metrics
from afsmc_pin.experiments.studies.distributions import Distribution, apply_draw
from afsmc_pin.experiments.studies.study_summary import ControllerSummary, summarise
from afsmc_pin.experiments.studies.sweep import Sweep, SweepCase
from afsmc_pin.experiments.studies.sweep_case import FULL_LOG, CaseResult, run_case
from afsmc_pin.experiments.studies.sweep_runner import check_resumable, run_sweeps
from afsmc_pin.experiments.studies.sweep_table import SweepTable, flatten_metrics
from afsmc_pin.shipped import find_config
from afsmc_pin.validation import StrictModel, validate

#: Largest config ``seed`` a sample can draw.
MAX_SAMPLE_SEED = 2**31 - 1
#: Plant steps of the dry run that lists the metric names before a study starts.
DRY_RUN_STEPS = 4
#: Most samples of a study: at 10⁴ samples the Wilson 95 % interval of a success rate is
#: at most ±1 %; more samples only cost time (each is validated before the study runs).
MAX_SAMPLES = 10_000


class StudyFile(StrictModel):
    """Schema of a Monte Carlo study file (see the module docstring)."""

    name: str | None = None
    description: str = ""
    base: str
    samples: int = pydantic.Field(100, ge=1, le=MAX_SAMPLES)
    seed: int = pydantic.Field(0, ge=0)
    controllers: list[str] = []
    overrides: dict[str, Any] = {}
    parameters: dict[str, Distribution] = pydantic.Field(min_length=1)
    criteria: list[str] = ["status == completed"]
    metrics: list[str] = []
    seed_per_sample: bool = True
    worst_cases: int = pydantic.Field(5, ge=0)

    @pydantic.field_validator("name")
    @classmethod
    def _safe_name(cls, value: str | None) -> str | None:
        return None if value is None else check_output_name(value)


@dataclass(frozen=True)
class Sample:
    """The draws of one sample.

    Attributes
    ----------
    index : the sample's number (0-based).
    overrides : dotted key -> new value (whole vectors for vector keys), ``seed`` included.
    columns : one column per drawn number: ``key`` or ``key[i]`` (0-based element).
    """

    index: int
    overrides: dict[str, Any]
    columns: dict[str, Any]


@dataclass(frozen=True)
class MonteCarloStudy:
    """A checked study file and the number of samples to run.

    Use :meth:`from_yaml`; every check of the module docstring is done there.
    """

    path: Path
    spec: StudyFile
    base_path: Path
    samples: int
    controllers: tuple[str, ...]
    criteria: tuple[Criterion, ...]
    base_values: dict[str, Any]

    @property
    def name(self) -> str:
        """The study's name (results directory)."""
        return self.spec.name or self.path.stem

    @classmethod
    def from_yaml(cls, path: str | Path, samples: int | None = None) -> MonteCarloStudy:
        """Load and check a study file; ``samples`` overrides the file's count."""
        path = find_config(path)
        spec = validate(StudyFile, read_yaml(path), "study")
        if samples is not None and not 1 <= samples <= MAX_SAMPLES:
            raise ConfigError("--samples", f"must be between 1 and {MAX_SAMPLES} (got {samples})")
        base = Path(spec.base).expanduser()
        base = base if base.is_absolute() else path.resolve().parent / base
        if not base.is_file():
            raise ConfigError(
                "study.base", f"file '{spec.base}' does not exist (looked for '{base}')"
            )
        data = read_yaml(base)
        for key, value in spec.overrides.items():
            set_dotted(data, key, copy.deepcopy(value))
        config = parse_config(data)
        resolved = config.model_dump(mode="json", by_alias=True)
        base_values = {
            key: _base_value(resolved, key, dist) for key, dist in spec.parameters.items()
        }
        controllers = tuple(
            check_labels(config, spec.controllers or [str(config.controller["type"])])
        )
        for label in controllers:
            build_experiment(config, base.parent, label)  # a bad controller stops it here
        criteria = tuple(
            Criterion.parse(text, f"study.criteria[{i}]") for i, text in enumerate(spec.criteria)
        )
        study = cls(
            path.resolve(),
            spec,
            base.resolve(),
            samples if samples is not None else spec.samples,
            controllers,
            criteria,
            base_values,
        )
        known = study.metric_names()
        check_metrics(criteria, known, "study.criteria")
        unknown = [name for name in spec.metrics if name not in known]
        if unknown:
            raise ConfigError(
                "study.metrics",
                f"unknown metric '{unknown[0]}' (metrics: {', '.join(sorted(known))})",
            )
        study.sweep  # noqa: B018 (every sample's config is validated here)
        return study

    # ------------------------------------------------------------------ draws
    def sample(self, index: int) -> Sample:
        """The draws of sample ``index`` (from its own generator: see the module docstring)."""
        rng = np.random.default_rng(np.random.SeedSequence(self.spec.seed, spawn_key=(index,)))
        overrides: dict[str, Any] = {}
        columns: dict[str, Any] = {}
        for key, distribution in self.spec.parameters.items():
            base = self.base_values[key]
            if isinstance(base, list):
                elements = distribution.elements or list(range(len(base)))
                draws = distribution.sample(rng, len(elements))
                value = list(base)
                for element, draw in zip(elements, draws, strict=True):
                    value[element] = apply_draw(base[element], draw, distribution.apply)
                    columns[f"{key}[{element}]"] = value[element]
            else:
                (draw,) = distribution.sample(rng, 1)
                value = apply_draw(base, draw, distribution.apply)
                columns[key] = value
            overrides[key] = value
        if self.spec.seed_per_sample:
            overrides["seed"] = columns["seed"] = int(rng.integers(0, MAX_SAMPLE_SEED))
        return Sample(index, overrides, columns)

    @cached_property
    def draws(self) -> tuple[Sample, ...]:
        """Every sample's draws, in order."""
        return tuple(self.sample(i) for i in range(self.samples))

    @cached_property
    def sweep(self) -> Sweep:
        """The study as a sweep: one case per (sample, controller), controllers fastest."""
        cases = [
            {**sample.overrides, "controller.type": label}
            for sample in self.draws
            for label in self.controllers
        ]
        return Sweep(
            self.base_path,
            cases=cases,
            overrides=self.spec.overrides,
            name=self.name,
            description=self.spec.description,
        )

    def metric_names(self) -> set[str]:
        """The flattened metric names a run reports, from a run of a few plant steps."""
        data = self.sweep_base_data()
        step = float(data.get("simulation", {}).get("step", 1e-3))
        period = float(data.get("controller", {}).get("period", step))
        set_dotted(data, "simulation.duration", DRY_RUN_STEPS * max(step, period))
        # The scheduled events lie beyond the dry run's few steps: it runs without them, and
        # each event's metrics column (``events[i]``, a record) is named from the list.
        events = data.pop("events", None) or []
        result = run_case(data, self.base_path.parent, SweepCase(0, {}), None, None, None)
        if not result.metrics:
            raise ConfigError("study.base", f"the base experiment cannot run: {result.message}")
        names = {"status", *flatten_metrics(result.metrics)}
        return names | {f"events[{number}]" for number in range(1, len(events) + 1)}

    def sweep_base_data(self) -> dict[str, Any]:
        """The base file with the study's overrides (no draws)."""
        data = read_yaml(self.base_path)
        for key, value in self.spec.overrides.items():
            set_dotted(data, key, copy.deepcopy(value))
        return data

    # ------------------------------------------------------------------ verdicts and rows
    def passed(self, result: CaseResult) -> bool:
        """Whether a run met every criterion."""
        row = {**flatten_metrics(result.metrics), "status": result.status}
        return all(criterion.met(row) for criterion in self.criteria)

    @property
    def summary_metrics(self) -> list[str]:
        """The metrics the summary and the plots show: ``metrics``, else the criteria's."""
        names = self.spec.metrics or [c.metric for c in self.criteria if c.metric != "status"]
        return list(dict.fromkeys(names))

    def rows(self, table: SweepTable) -> list[dict[str, Any]]:
        """One row per (sample, controller): draws, status, verdict, every metric."""
        rows = []
        for result in table.results:
            sample = self.draws[result.case.index // len(self.controllers)]
            metrics = flatten_metrics(result.metrics)
            verdict = {**metrics, "status": result.status}
            failed = [c.text for c in self.criteria if not c.met(verdict)]
            rows.append(
                {
                    "sample": sample.index,
                    "controller": self.controllers[result.case.index % len(self.controllers)],
                    **sample.columns,
                    "status": result.status,
                    "message": result.message,
                    "passed": not failed,
                    "failed_criteria": "; ".join(failed),
                    "violation": sum(c.violation(verdict) for c in self.criteria),
                    **{k: v for k, v in metrics.items() if k != "status"},
                }
            )
        return rows

    def summaries(self, rows: Sequence[Mapping[str, Any]]) -> dict[str, ControllerSummary]:
        """Per controller: success rate, its Wilson interval, percentiles of the metrics."""
        return {
            label: summarise([r for r in rows if r["controller"] == label], self.summary_metrics)
            for label in self.controllers
        }

    def worst(self, rows: Sequence[Mapping[str, Any]]) -> list[Mapping[str, Any]]:
        """Per controller, the ``worst_cases`` failed rows furthest from the criteria."""
        worst: list[Mapping[str, Any]] = []
        for label in self.controllers:
            failed = [r for r in rows if r["controller"] == label and not r["passed"]]
            failed.sort(key=lambda r: (-r["violation"], r["sample"]))
            worst += failed[: self.spec.worst_cases]
        return worst

    def rerun_command(self, row: Mapping[str, Any]) -> str:
        """The ``afsmc-pin run`` command that reruns one row's sample and controller."""
        sample = self.draws[int(row["sample"])]
        overrides = {
            **self.spec.overrides,
            **sample.overrides,
            "controller.type": row["controller"],
        }
        base = _display_path(self.base_path)
        sets = " ".join(
            f"--set {shlex.quote(f'{key}={_yaml_text(value)}')}" for key, value in overrides.items()
        )
        return f"afsmc-pin run {shlex.quote(base)} {sets}"


def check_case(data: dict[str, Any], base_dir: Path) -> str:
    """Build (not run) one case's experiment: ``''`` if it builds, else why not.

    Runs in a worker process (a module-level function of plain arguments).
    """
    try:
        build_experiment(parse_config(data), base_dir)
    except AfsmcError as error:
        return str(error)
    return ""


def check_samples(
    study: MonteCarloStudy, executor: Executor | None = None, progress: bool = True
) -> None:
    """Build every sample's experiment (with the study's first controller) on ``executor``.

    The schema cannot know everything a plugin checks when it is built (a drawn stiffness
    below zero, a surface normal of zero length): each sample is built before any study
    run starts, so a distribution that draws invalid configs stops the study at once.

    Raises
    ------
    ConfigError
        Naming the first sample (by index) that cannot be built, its draws and why.
    """
    sweep = study.sweep
    cases = sweep.expand()[:: len(study.controllers)]
    tasks = [Task(check_case, (sweep.case_data(case), sweep.base_dir)) for case in cases]
    executor = executor if executor is not None else SerialExecutor()
    problems: dict[int, str] = {}
    bar = tqdm(
        total=len(tasks), desc="checking samples", unit="sample", file=sys.stderr,
        disable=not progress, leave=False,
    )  # fmt: skip
    try:
        for index, message in executor.run(tasks):
            bar.update(1)
            if message:
                problems[index] = message
    finally:
        bar.close()
    if problems:
        index = min(problems)
        drawn = ", ".join(
            f"{key} = {_yaml_text(value)}" for key, value in study.draws[index].columns.items()
        )
        raise ConfigError(
            "study.parameters",
            f"{len(problems)} of {len(tasks)} samples draw a config that cannot run; the first, "
            f"sample {index} ({drawn}): {problems[index]}",
        )


def run_study(
    study: MonteCarloStudy,
    out_dir: Path,
    executor: Executor | None = None,
    resume: bool = False,
    keep_logs: Path | None = None,
    progress: bool = True,
) -> list[dict[str, Any]]:
    """Run every sample of a study; return its rows (in sample, then controller order).

    Parameters
    ----------
    study : the checked study.
    out_dir : results directory: ``results.jsonl`` (the journal, one line per finished
        run), ``results.csv`` (rewritten as runs finish), ``sweep.yaml``.
    executor : where the runs go (default: this process).
    resume : keep the runs the journal already has (same config), run the others.
    keep_logs : directory for each run's ``case_NNN/`` (log, metrics, config); None keeps
        no logs (the workers send back metrics only).
    progress : progress bar (runs done, failures, time left).

    Every sample is built first (:func:`check_samples`): an invalid draw stops the study
    before anything runs.
    """
    if resume:
        check_resumable(Path(out_dir), study.sweep)  # before the samples are built
    check_samples(study, executor, progress)
    (table,) = run_sweeps(
        [study.sweep],
        out_dirs=[out_dir],
        progress=progress,
        log_selection=FULL_LOG if keep_logs is not None else None,
        label=f"montecarlo {study.name}",
        executor=executor,
        resume=resume,
        case_dirs=[keep_logs],
        failed=lambda result: not study.passed(result),
    )
    return study.rows(table)


# ---------------------------------------------------------------------- helpers
def _base_value(resolved: Mapping[str, Any], key: str, distribution: Any) -> Any:
    """The base config's value at ``key`` (a number or a vector of numbers), checked."""
    where = f"study.parameters.{key}"
    node: Any = resolved
    for part in key.split("."):
        if not isinstance(node, Mapping) or part not in node:
            raise ConfigError(where, f"'{key}' is not a key of the base config")
        node = node[part]
    numeric = distribution.apply != "value"
    if isinstance(node, Mapping):
        raise ConfigError(where, f"is a mapping ({', '.join(node)}); name one of its keys")
    if isinstance(node, list):
        if distribution.elements is not None:
            bad = [i for i in distribution.elements if i >= len(node)]
            if bad:
                raise ConfigError(
                    where, f"elements {bad} out of range (the vector has {len(node)})"
                )
        if numeric and not all(_is_number(v) for v in node):
            raise ConfigError(where, f"apply: {distribution.apply} needs numbers (got {node})")
        return list(node)
    if distribution.elements is not None:
        raise ConfigError(where, f"elements given but the base value {node!r} is not a vector")
    if numeric and not _is_number(node):
        raise ConfigError(
            where, f"apply: {distribution.apply} needs a number (base value {node!r})"
        )
    return node


def _is_number(value: Any) -> bool:
    return (
        isinstance(value, (int, float))
        and not isinstance(value, bool)
        and math.isfinite(float(value))
    )


def _yaml_text(value: Any) -> str:
    """``value`` as ``--set`` reads it back: plain text if YAML gives it back, else JSON."""
    if isinstance(value, str) and yaml.safe_load(value) == value:
        return value
    return json.dumps(value)


def _display_path(path: Path) -> str:
    """``path`` relative to the working directory when it is inside it, else absolute."""
    try:
        return str(path.relative_to(Path.cwd()))
    except ValueError:
        return str(path)
