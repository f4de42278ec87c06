"""``afsmc-pin montecarlo``: an experiment over draws of its uncertain parameters."""

from __future__ import annotations

import argparse
import contextlib
import shlex
import time
from pathlib import Path
from typing import Any

from afsmc_pin.commands.common import (
    add_out_argument,
    add_workers_argument,
    executor_from_args,
    output_path,
)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``montecarlo``."""
    parser = subparsers.add_parser(
        "montecarlo",
        help="run an experiment over random draws of its uncertainties; success rates",
        description="Run a Monte Carlo study file (base experiment, distributions over "
        "dotted keys, seed, success criteria, controllers compared on the same draws) on "
        "local worker processes or a dask.distributed cluster. Writes results.jsonl (as "
        "runs finish), rows.csv/rows.parquet (one row per sample and controller), "
        "summary.json/summary.md (success rate, Wilson 95 % interval, percentiles), plots/ "
        "and report.md/report.html ending with the worst cases and the command that reruns "
        "each. Exit code 0 when the study ran, 2 for bad input.",
    )
    parser.add_argument("study", type=Path, help="study YAML file")
    parser.add_argument(
        "--samples", type=int, default=None, help="number of samples (default: the file's)"
    )
    add_workers_argument(parser)
    parser.add_argument(
        "--resume",
        action="store_true",
        help="continue an interrupted study in --out: finished runs are kept (same draws)",
    )
    add_out_argument(parser, "runs/montecarlo/NAME")
    parser.add_argument(
        "--keep-logs",
        type=output_path,
        default=None,
        metavar="DIR",
        help="write each run's log, metrics and config into DIR/case_NNN (default: none)",
    )
    parser.add_argument("--no-plots", action="store_true", help="skip the plots")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    return parser


def main(args: argparse.Namespace) -> int:
    """Check the study, run it, write its outputs, print the summary."""
    from afsmc_pin.experiments.studies.montecarlo import MonteCarloStudy
    from afsmc_pin.output_files import is_held, locked_output_dir, output_subdirectory

    study = MonteCarloStudy.from_yaml(args.study, args.samples)
    out_dir = args.out if args.out is not None else Path("runs") / "montecarlo" / study.name
    with contextlib.ExitStack() as held:
        held.enter_context(locked_output_dir(out_dir))
        if args.keep_logs is not None and not is_held(args.keep_logs):
            held.enter_context(locked_output_dir(args.keep_logs, "--keep-logs"))
        if not args.no_plots:
            output_subdirectory(out_dir, "plots", create=False)  # a link: refused before runs
        return _run(args, study, out_dir)


def _run(args: argparse.Namespace, study: Any, out_dir: Path) -> int:
    """Run the study into the locked ``out_dir``, write its outputs, print the summary."""
    from afsmc_pin.experiments.studies.montecarlo import run_study
    from afsmc_pin.experiments.studies.study_report import summary_markdown, write_study_outputs

    runs = study.samples * len(study.controllers)
    with executor_from_args(args, runs) as executor:
        where = executor.description
        print(
            f"montecarlo '{study.name}': {study.samples} samples × {len(study.controllers)} "
            f"controller(s) = {runs} runs on {where}",
            flush=True,
        )
        start = time.perf_counter()
        rows = run_study(
            study, out_dir, executor, args.resume, args.keep_logs, progress=not args.quiet
        )
        elapsed = time.perf_counter() - start
    command = " ".join(
        ["afsmc-pin montecarlo", shlex.quote(str(args.study)), f"--samples {study.samples}"]
        + ([f"--workers {args.workers}"] if args.workers != 1 else [])
        + (["--dask"] if args.dask else [])
        + ([f"--scheduler {args.scheduler}"] if args.scheduler else [])
    )
    files = write_study_outputs(study, rows, out_dir, command, where, plots=not args.no_plots)
    print(summary_markdown(study, study.summaries(rows)))
    print(f"{runs} runs in {elapsed:.1f} s; report in {files.markdown} and {files.html}")
    return 0
