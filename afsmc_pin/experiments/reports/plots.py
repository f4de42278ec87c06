"""PNG plots of one run: force, position, torques, joints, sliding variables, adaptation."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from afsmc_pin.output_files import atomic_savefig  # noqa: E402
from afsmc_pin.robot.task_space import ORIENTATION_AXES  # noqa: E402


def time_figure(rows: int, title: str) -> tuple[Any, np.ndarray]:
    """A figure of ``rows`` stacked panels sharing the time axis, and its panels."""
    figure, axes = plt.subplots(rows, 1, figsize=(7, 2.4 * rows + 0.6), sharex=True, squeeze=False)
    figure.suptitle(title)
    return figure, axes[:, 0]


def save_time_figure(figure: Any, path: Path) -> Path:
    """Label the time axis, write the PNG, close the figure; return ``path``."""
    figure.axes[-1].set_xlabel("t [s]")
    figure.tight_layout()
    atomic_savefig(figure, path, dpi=110)
    plt.close(figure)
    return path


def mark_events(axis: Any, events: list[dict[str, Any]]) -> None:
    """Mark scheduled events on a time panel: a line at each start, a band over intervals."""
    for event in events:
        start, end = float(event["start"]), event.get("end")
        axis.axvline(start, color="tab:red", linewidth=0.8, alpha=0.6)
        if end is not None:
            axis.axvspan(start, float(end), color="tab:red", alpha=0.12)
        axis.annotate(
            event["type"], (start, 1.0), xycoords=("data", "axes fraction"),
            fontsize=7, color="tab:red", rotation=90, va="top", ha="right",
        )  # fmt: skip


def plot_run(
    arrays: dict[str, np.ndarray],
    axes_names: list[str],
    out_dir: Path,
    events: list[dict[str, Any]] | None = None,
) -> list[Path]:
    """Write the standard plots of a run into ``out_dir``; return their paths.

    ``events`` (the records of ``meta['events']``) are marked on the force plot; a run with
    online estimates (``est_*`` fields) also gets ``estimates.png``.
    """
    t = arrays["t"]
    paths = []

    figure, (force_axis,) = time_figure(1, "Contact force")
    force_axis.plot(t, arrays["F"][:, 0], label="F (true)")
    if "F_measured" in arrays and events:
        force_axis.plot(t, arrays["F_measured"][:, 0], label="F (measured)", linewidth=0.8)
    force_axis.plot(t, arrays["F_d"][:, 0], "--", label="F_d")
    force_axis.set_ylabel("F [N]")
    force_axis.legend()
    mark_events(force_axis, events or [])
    paths.append(save_time_figure(figure, out_dir / "force.png"))

    if "est_stiffness" in arrays:
        figure, (k_axis, point_axis, normal_axis) = time_figure(3, "Online environment estimate")
        k_axis.plot(t, arrays["est_stiffness"])
        k_axis.set_ylabel("k̂ [N/m]")
        for values, axis, unit in (
            (arrays["est_surface_point"], point_axis, "surface point [m]"),
            (arrays["est_normal"], normal_axis, "normal n̂"),
        ):
            for i, name in enumerate("xyz"):
                axis.plot(t, values[:, i], label=name)
            axis.set_ylabel(unit)
            axis.legend()
        for axis in (k_axis, point_axis, normal_axis):
            mark_events(axis, events or [])
        paths.append(save_time_figure(figure, out_dir / "estimates.png"))

    figure, position_axes = time_figure(len(axes_names), "Task position")
    for i, (axis, name) in enumerate(zip(position_axes, axes_names, strict=True)):
        axis.plot(t, arrays["x"][:, i], label=name)
        axis.plot(t, arrays["x_d"][:, i], "--", label=name + "_d")
        axis.set_ylabel(f"{name} [{'rad' if name in ORIENTATION_AXES else 'm'}]")
        axis.legend()
    paths.append(save_time_figure(figure, out_dir / "position.png"))

    for key, title, unit, filename in (
        ("tau", "Joint torques", "τ [N·m]", "torques.png"),
        ("q", "Joint angles", "q [rad]", "joints.png"),
        ("s", "Sliding variables (eq. 16)", "s [rad/s]", "sliding.png"),
    ):
        figure, (axis,) = time_figure(1, title)
        for j in range(arrays[key].shape[1]):
            axis.plot(t, arrays[key][:, j], label=f"joint {j + 1}")
        axis.set_ylabel(unit)
        axis.legend()
        paths.append(save_time_figure(figure, out_dir / filename))

    adaptive = [
        key for key in ("ctrl_K_P", "ctrl_K_I", "ctrl_e_hat", "ctrl_theta_hat") if key in arrays
    ]
    if adaptive:
        figure, panels = time_figure(len(adaptive), "Adapted parameters (eq. 44)")
        for axis, key in zip(panels, adaptive, strict=True):
            values = arrays[key].reshape(len(t), -1)
            axis.plot(t, values)
            axis.set_ylabel(key.removeprefix("ctrl_"))
        paths.append(save_time_figure(figure, out_dir / "adaptation.png"))
    return paths
