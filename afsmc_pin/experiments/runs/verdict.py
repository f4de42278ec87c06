"""The task verdict of a run: ``met`` or ``missed``, against stated criteria.

A run's status says whether the simulation reached its end; the verdict says whether the
task was done: a run can complete with the force stuck far from its set-point.
"""

from __future__ import annotations

from typing import Any, NamedTuple, cast

import numpy as np

from afsmc_pin.experiments.config import TaskCriteria
from afsmc_pin.robot.task_space import ORIENTATION_AXES, POSITION_AXES

#: Default force tolerance: this fraction of |F_d| at the end of the run ...
FORCE_TOLERANCE_RELATIVE = 0.05
#: ... but at least this much [N].
FORCE_TOLERANCE_MIN = 0.5


class TaskVerdict(NamedTuple):
    """Whether a run met its task.

    Attributes
    ----------
    met : True if every criterion holds.
    reasons : one sentence per criterion that failed (empty if met).
    force_error_max : max |F − F_d| over the judged window, true force [N] (None: no rows).
    force_tolerance : the tolerance it was judged against [N].
    position_error_max : largest tangential error of a position axis in the window [m]
        (None: no position axis or no rows).
    tilt_error_max : largest error of the tool's tilt to the normal in the window [deg]
        (None: the tool does not follow the normal).
    window_start : time the judged window starts [s].
    orientation_error_max : largest orientation error in the window [deg], measured and
        reported, not judged here (:func:`orientation_error_deg`; None: no rotation axis).
    """

    met: bool
    reasons: list[str]
    force_error_max: float | None
    force_tolerance: float
    position_error_max: float | None
    window_start: float
    tilt_error_max: float | None = None
    orientation_error_max: float | None = None

    def as_metrics(self) -> dict[str, Any]:
        """The verdict as JSON-ready metrics (``task`` is ``met`` or ``missed``)."""
        return {
            "task": "met" if self.met else "missed",
            "task_reasons": list(self.reasons),
            "task_window_start_s": self.window_start,
            "task_force_error_max_N": self.force_error_max,
            "task_force_tolerance_N": self.force_tolerance,
            "task_position_error_max_m": self.position_error_max,
            "task_tilt_error_max_deg": self.tilt_error_max,
            "task_orientation_error_max_deg": self.orientation_error_max,
        }


def orientation_error_deg(axes: list[str], error: np.ndarray) -> np.ndarray | None:
    """The tool's orientation error on each row [deg], (N,); None without rotation axes.

    The norm of the orientation rows of the task error x̃ (``error``, (N, m)): with all of
    ``rx, ry, rz`` the angle of R R_dᵀ (the SO(3) log), with a subset the norm of the
    selected components of φ − φ_d (see :func:`~afsmc_pin.robot.task_space.task_error`).
    """
    columns = [i for i, axis in enumerate(axes) if axis in ORIENTATION_AXES]
    if not columns:
        return None
    return np.degrees(np.linalg.norm(error[:, columns], axis=1))


def judge_task(
    arrays: dict[str, np.ndarray],
    axes: list[str],
    position_error: np.ndarray,
    status: str,
    criteria: TaskCriteria,
    tilt_error_deg: np.ndarray | None = None,
) -> TaskVerdict:
    """Judge a run against ``criteria`` (see :class:`TaskCriteria`).

    Parameters
    ----------
    arrays : the log; ``F`` is the true contact force.
    axes : task axis names.
    position_error : tangential task position error per row, shape (N, m) [m, rad] (its
        orientation rows the orientation error, :func:`orientation_error_deg`).
    status : how the run ended; anything but ``completed`` misses the task.
    criteria : the config's ``task`` section.
    tilt_error_deg : per row, the error of the tool's tilt to the inward normal [deg] when
        the tool follows the normal (judged against ``task.tilt_tolerance``), else None.
    """
    reasons: list[str] = []
    if status != "completed":
        reasons.append(f"the run did not complete (status {status})")
    t = arrays.get("t", np.zeros(0))
    if t.size == 0:
        reasons.append("nothing was logged")
        return TaskVerdict(False, reasons, None, criteria.force_tolerance or 0.0, None, 0.0)
    start = max(float(t[-1]) - criteria.window, float(t[0]))
    window = t >= start
    F, F_d = arrays["F"][window, 0], arrays["F_d"][window, 0]
    tolerance = criteria.force_tolerance
    if tolerance is None:
        tolerance = max(FORCE_TOLERANCE_MIN, FORCE_TOLERANCE_RELATIVE * abs(float(F_d[-1])))
    force_error = float(np.max(np.abs(F - F_d)))
    if force_error > tolerance:
        reasons.append(
            f"|F - F_d| reached {force_error:.3g} N after t = {start:g} s "
            f"(task.force_tolerance {tolerance:.3g} N)"
        )
    columns = [i for i, axis in enumerate(axes) if axis in POSITION_AXES]
    position_max = None
    if columns:
        position_max = float(np.max(np.abs(position_error[np.ix_(window, cast(Any, columns))])))
        if position_max > criteria.position_tolerance:
            reasons.append(
                f"tangential position error reached {position_max:.3g} m after t = {start:g} s "
                f"(task.position_tolerance {criteria.position_tolerance:g} m)"
            )
    tilt_max = None
    if tilt_error_deg is not None:
        tilt_max = float(np.nanmax(tilt_error_deg[window], initial=0.0))
        if tilt_max > criteria.tilt_tolerance:
            reasons.append(
                f"the tool's tilt to the surface normal was off by {tilt_max:.3g}° after "
                f"t = {start:g} s (task.tilt_tolerance {criteria.tilt_tolerance:g}°)"
            )
    orientation = orientation_error_deg(axes, position_error)
    orientation_max = None if orientation is None else float(np.max(orientation[window]))
    return TaskVerdict(
        not reasons, reasons, force_error, tolerance, position_max, start, tilt_max,
        orientation_max,
    )  # fmt: skip
