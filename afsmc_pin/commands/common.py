"""Arguments and printing shared by several sub-commands."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from afsmc_pin.exceptions import ConfigError

if TYPE_CHECKING:
    from afsmc_pin.experiments.executor import Executor


def add_config_arguments(parser: argparse.ArgumentParser) -> None:
    """CONFIG positional (default: the paper's nominal experiment) and ``--set``."""
    parser.add_argument(
        "config",
        nargs="?",
        default=None,
        help="experiment YAML file (default: configs/paper/nominal.yaml)",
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
        default=None,
        metavar="ADDRESS",
        help="run on an existing dask.distributed scheduler, e.g. tcp://host:8786",
    )


def executor_from_args(args: argparse.Namespace) -> Executor:
    """The executor ``--workers``, ``--dask`` and ``--scheduler`` ask for (checked)."""
    from afsmc_pin.experiments.executor import make_executor

    checked_workers(args.workers)
    return make_executor(args.workers, args.scheduler, args.dask)


def arm_study_inputs(
    args: argparse.Namespace, default_globs: tuple[str, ...]
) -> tuple[list[Path], tuple[str, ...]]:
    """The configs and controllers of an arms × controllers study.

    ``args.configs`` or the files of ``default_globs`` under the project; ``--controllers
    A,B`` or acceptance's six.
    """
    from afsmc_pin.experiments.acceptance import DEFAULT_CONTROLLERS
    from afsmc_pin.experiments.config import PROJECT_ROOT

    paths = [Path(path) for path in args.configs] or sorted(
        path for pattern in default_globs for path in PROJECT_ROOT.glob(pattern)
    )
    controllers = (
        tuple(DEFAULT_CONTROLLERS)
        if args.controllers is None
        else tuple(name.strip() for name in args.controllers.split(",") if name.strip())
    )
    return paths, controllers


def checked_workers(workers: int) -> int:
    """``workers`` if it is at least 1, else a :class:`ConfigError` naming ``--workers``."""
    if workers < 1:
        raise ConfigError("--workers", f"must be at least 1 (got {workers})")
    return workers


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
