"""Arguments and printing shared by several sub-commands."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from afsmc_pin.experiments.executors.executor import Executor


def positive_number(text: str) -> float:
    """A command-line number that must be finite and > 0."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"invalid value '{text}': give a number > 0")
    return value


def add_config_arguments(parser: argparse.ArgumentParser) -> None:
    """CONFIG positional (default: the paper's nominal experiment) and ``--set``."""
    parser.add_argument(
        "config",
        nargs="?",
        default=None,
        help="experiment YAML file, or a shipped config's name such as arms/ur5_wall "
        "('afsmc-pin configs' lists them; default: paper/nominal, the paper's nominal case)",
    )
    add_override_argument(parser)


def add_override_argument(
    parser: argparse.ArgumentParser,
    help: str = "override a config value, e.g. --set controller.K_P0=150 (repeatable)",
) -> None:
    """``--set KEY=VALUE`` (repeatable), collected in ``args.overrides``."""
    parser.add_argument(
        "--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE", help=help
    )


def output_path(text: str) -> Path:
    """An output path from the command line (``--out``, ``--keep-logs``, ``--html``).

    ``''`` would be the working directory (``Path('')`` is ``.``): refused, as is a NUL byte.
    """
    if not text.strip():
        raise argparse.ArgumentTypeError("is empty: give a path (use '.' for this directory)")
    if "\0" in text:
        raise argparse.ArgumentTypeError(f"{text!r} holds a NUL byte: give a path")
    return Path(text)


def add_out_argument(parser: argparse.ArgumentParser, default: str) -> None:
    """``--out DIR``: the results directory, locked while the command writes into it."""
    parser.add_argument(
        "--out",
        type=output_path,
        default=None,
        metavar="DIR",
        help=f"output directory (default: {default}); one command at a time writes into it",
    )


def add_workers_argument(parser: argparse.ArgumentParser) -> None:
    """``--workers N``, ``--dask`` and ``--scheduler ADDRESS``: where a study's runs go."""
    parser.add_argument(
        "--workers",
        type=int,
        default=1,
        help="worker processes (default: 1, this process); a local process pool, or a dask "
        "LocalCluster with --dask",
    )
    parser.add_argument(
        "--dask",
        action="store_true",
        help="run on a dask.distributed LocalCluster of --workers processes",
    )
    parser.add_argument(
        "--scheduler",
        type=scheduler_argument,
        default=None,
        metavar="ADDRESS",
        help="run on an existing dask.distributed scheduler, e.g. tcp://host:8786",
    )


def scheduler_argument(text: str) -> str:
    """``--scheduler``: checked to be ``tcp://host:port`` before anything connects."""
    from afsmc_pin.exceptions import ConfigError
    from afsmc_pin.experiments.executors.dask_cluster import checked_scheduler_address

    try:
        return str(checked_scheduler_address(text))
    except ConfigError as error:
        raise argparse.ArgumentTypeError(error.message) from None


def executor_from_args(args: argparse.Namespace, tasks: int | None = None) -> Executor:
    """The executor ``--workers``, ``--dask`` and ``--scheduler`` ask for (checked).

    ``tasks``: how many tasks will run, if known (no more local workers start).
    """
    from afsmc_pin.experiments.executors.executor import make_executor

    return make_executor(args.workers, args.scheduler, args.dask, tasks)


def arm_study_inputs(
    args: argparse.Namespace, default_globs: tuple[str, ...]
) -> tuple[list[Path], tuple[str, ...]]:
    """The configs and controllers of an arms × controllers study.

    ``args.configs`` (files or shipped names) or the shipped configs matching
    ``default_globs``; ``--controllers A,B`` or acceptance's six.
    """
    from afsmc_pin.experiments.studies.acceptance import DEFAULT_CONTROLLERS
    from afsmc_pin.shipped import SHIPPED_CONFIGS, find_config

    paths = [find_config(path) for path in args.configs] or sorted(
        path for pattern in default_globs for path in SHIPPED_CONFIGS.glob(pattern)
    )
    controllers = (
        tuple(DEFAULT_CONTROLLERS)
        if args.controllers is None
        else tuple(name.strip() for name in args.controllers.split(",") if name.strip())
    )
    return paths, controllers


def recorded_command(name: str, args: argparse.Namespace, options: list[str]) -> str:
    """The command line that made a table: ``afsmc-pin NAME CONFIG... OPTIONS --set k=v...``.

    ``args.configs`` and ``args.overrides`` (shell-quoted) around ``options``, so the line
    written beside the numbers makes them again.
    """
    import shlex

    words = ["afsmc-pin", name, *map(str, args.configs), *options]
    words += [word for text in args.overrides for word in ("--set", shlex.quote(text))]
    return " ".join(words)


def progress_bar(
    duration: float, label: str, enabled: bool
) -> tuple[Callable[[float], None] | None, Any]:
    """A tqdm bar over simulated time, or (None, None) when disabled."""
    if not enabled:
        return None, None
    from tqdm import tqdm

    bar = tqdm(
        total=duration,
        desc=label,
        unit="s",
        file=sys.stderr,
        leave=False,
        bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.2f}/{total:.2f} s sim [{elapsed}]",
    )

    def update(t: float) -> None:
        bar.update(t - bar.n)

    return update, bar


def format_metrics(metrics: dict[str, Any]) -> str:
    """Metrics as aligned ``key: value`` lines."""
    width = max(len(key) for key in metrics)
    lines = []
    for key, value in metrics.items():
        if isinstance(value, float):
            text = f"{value:.6g}"
        elif isinstance(value, list):
            text = (
                "["
                + ", ".join(
                    f"{item:.6g}" if isinstance(item, float) else str(item) for item in value
                )
                + "]"
            )
        elif isinstance(value, dict):
            text = ", ".join(
                f"{k}: {v:.6g}" if isinstance(v, float) else f"{k}: {v}" for k, v in value.items()
            )
        else:
            text = str(value)
        lines.append(f"  {key.ljust(width)}  {text}")
    return "\n".join(lines)
