"""A run directory read back for viewing: its robot, its surface and the logged motion."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from afsmc_pin.exceptions import RunDirectoryError
from afsmc_pin.experiments.config import ExperimentConfig, parse_config
from afsmc_pin.experiments.runs.build import load_robot
from afsmc_pin.experiments.safe_yaml import read_yaml
from afsmc_pin.geometry.surface import SURFACES, Surface
from afsmc_pin.registry import build_plugin
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.task_space import AXIS_ROWS, POSITION_AXES
from afsmc_pin.simulation.log import load_log
from afsmc_pin.viz.scene import desired_force_world

#: Log fields the viewer needs, with the shape it expects (N rows, n joints, m task axes).
REQUIRED_FIELDS = {
    "t": "(N,)",
    "q": "(N, n)",
    "x_d": "(N, m)",
    "F_d": "(N, 1)",
    "position_world": "(N, 3)",
    "wrench": "(N, 3)",
}


@dataclass(frozen=True)
class RunData:
    """What a viewer shows of one run.

    Attributes
    ----------
    run_dir : the run directory.
    config : the resolved config the run was made with (``config.yaml``).
    robot : the plant's robot model, loaded as the simulator loads it.
    surface : the true contact surface.
    t : time of each log row [s], shape (N,).
    q : joint positions [rad], shape (N, n).
    position_world : true world position of the task frame [m], shape (N, 3).
    desired_world : desired task-frame position in the world [m], shape (N, 3) (see
        :func:`desired_world_positions`).
    wrench : force the end effector exerts on the environment, world frame [N], shape (N, 3).
    desired_force : F_d along the true inward normal at the contact point, world [N], (N, 3).
    meta : the log's metadata (status, axes, joint names...).
    metrics : the run's ``metrics.json`` (empty if the directory has none).
    """

    run_dir: Path
    config: ExperimentConfig
    robot: RobotModel
    surface: Surface
    t: np.ndarray
    q: np.ndarray
    position_world: np.ndarray
    desired_world: np.ndarray
    wrench: np.ndarray
    desired_force: np.ndarray
    meta: dict[str, Any]
    metrics: dict[str, Any] = field(default_factory=dict)

    @property
    def duration(self) -> float:
        """Logged time span [s]."""
        return float(self.t[-1] - self.t[0])


def desired_world_positions(
    x_d: np.ndarray, axes: list[str] | tuple[str, ...], position_world: np.ndarray
) -> np.ndarray:
    """The desired task-frame position in the world, one row per log row [m], shape (N, 3).

    Task position axes take their desired value from ``x_d``; the world coordinates that are
    not task axes (and orientation axes) take the actual position, so the desired path lies
    where the task frame would be if it tracked ``x_d`` exactly.

    Parameters
    ----------
    x_d : desired task coordinates, shape (N, m), columns in the order of ``axes``.
    axes : task axis names (``x, y, z, rx, ry, rz``).
    position_world : actual task-frame position [m], shape (N, 3).
    """
    desired = np.array(position_world, dtype=float)
    for column, axis in enumerate(axes):
        if axis in POSITION_AXES:
            desired[:, AXIS_ROWS[axis]] = x_d[:, column]
    return desired


def _check_fields(arrays: dict[str, np.ndarray], log_path: Path, nq: int, m: int) -> None:
    missing = [name for name in REQUIRED_FIELDS if name not in arrays]
    if missing:
        raise RunDirectoryError(
            f"log '{log_path}' lacks the fields the viewer needs: {', '.join(missing)} "
            f"(needs {', '.join(f'{k} {v}' for k, v in REQUIRED_FIELDS.items())}; "
            f"it has: {', '.join(sorted(arrays)) or 'nothing'})"
        )
    rows = len(arrays["t"])
    expected = {"t": (rows,), "q": (rows, nq), "x_d": (rows, m), "F_d": (rows, 1)}
    expected |= {"position_world": (rows, 3), "wrench": (rows, 3)}
    for name, shape in expected.items():
        if arrays[name].shape != shape:
            raise RunDirectoryError(
                f"log '{log_path}': field '{name}' has shape {arrays[name].shape}, the run's "
                f"robot and task axes need {shape}"
            )
    if rows == 0:
        raise RunDirectoryError(f"log '{log_path}' has no rows: nothing to show")
    for name in expected:
        if not np.all(np.isfinite(arrays[name])):
            raise RunDirectoryError(
                f"log '{log_path}': field '{name}' holds non-finite values; a diverged run "
                "keeps only its finite rows, this log was written otherwise"
            )


def read_metrics(path: Path) -> dict[str, Any]:
    """A run's ``metrics.json`` (a JSON object); {} if absent. Corrupt: RunDirectoryError."""
    if not path.exists():
        return {}
    try:
        metrics = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as error:
        reason = str(error).splitlines()[0]
        raise RunDirectoryError(f"'{path}' is not a readable metrics file: {reason}") from None
    if not isinstance(metrics, dict):
        raise RunDirectoryError(
            f"'{path}' is not a metrics file of afsmc-pin: it holds a {type(metrics).__name__}, "
            "not an object"
        )
    return metrics


def load_run(run_dir: str | Path, trust_plugins: bool = False) -> RunData:
    """Read ``config.yaml`` and ``log.npz`` of a run directory written by ``afsmc-pin run``.

    A run directory may come from someone else: its ``config.yaml`` may name
    ``package.module:Class`` plugins, which are imported (their code runs) only with
    ``trust_plugins``; otherwise such a name is a :class:`ConfigError`.

    Parameters
    ----------
    run_dir : the run directory.
    trust_plugins : allow importing the plugins the config names.

    Raises
    ------
    RunDirectoryError
        If the directory, its log or its config is missing, or the log lacks a field the
        viewer needs or has one of the wrong shape.
    ConfigError
        If ``config.yaml`` is not a valid experiment config.
    """
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise RunDirectoryError(f"run directory '{run_dir}' does not exist")
    log_path, config_path = run_dir / "log.npz", run_dir / "config.yaml"
    if not log_path.is_file():
        raise RunDirectoryError(
            f"no log at '{log_path}' (a run directory written by 'afsmc-pin run' holds "
            "log.npz and config.yaml)"
        )
    if not config_path.is_file():
        raise RunDirectoryError(
            f"no config at '{config_path}' (the viewer needs the run's robot and surface)"
        )
    config = parse_config(read_yaml(config_path))
    robot = load_robot(config.robot, run_dir)
    metrics = read_metrics(run_dir / "metrics.json")
    surface: Surface = build_plugin(
        SURFACES, config.environment.surface, "environment.surface", allow_import=trust_plugins
    )
    arrays, meta = load_log(log_path)
    axes = list(config.robot.task_axes)
    _check_fields(arrays, log_path, robot.nq, len(axes))
    position_world = np.asarray(arrays["position_world"], dtype=float)
    return RunData(
        run_dir=run_dir,
        config=config,
        robot=robot,
        surface=surface,
        t=np.asarray(arrays["t"], dtype=float),
        q=np.asarray(arrays["q"], dtype=float),
        position_world=position_world,
        desired_world=desired_world_positions(arrays["x_d"], axes, position_world),
        wrench=np.asarray(arrays["wrench"], dtype=float),
        desired_force=desired_force_world(surface, position_world, arrays["F_d"]),
        meta=meta,
        metrics=metrics,
    )
