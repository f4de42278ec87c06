"""Performance metrics of one run, computed from its log."""

from __future__ import annotations

from typing import Any

import numpy as np

from afsmc_pin.experiments.config import TaskCriteria
from afsmc_pin.experiments.runs.posture_drift import posture_drift, reference_state
from afsmc_pin.experiments.runs.verdict import judge_task, orientation_error_deg
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.robot_state import RobotState
from afsmc_pin.robot.so3 import exp3_into
from afsmc_pin.robot.task_space import TaskSpace, task_error

#: Band of the force settling time, relative to |F_d| at the end of the run.
SETTLING_BAND = 0.02
#: Window at the end of the run for the steady-state force error [s].
STEADY_WINDOW = 2.0
#: Position errors are measured after this time [s].
POSITION_AFTER = 3.0
#: Torque total variation is measured after this time (skips the initial kick) [s].
TORQUE_TV_AFTER = 0.1
#: Band around F_d within which the force counts as recovered after an event, × |F_d|.
RECOVERY_BAND = 0.05
#: A joint slower than this counts as stuck [rad/s] (the Pinocchio plant's stuck joints are
#: at exactly 0; MuJoCo's soft friction loss creeps at ~10⁻⁶ rad/s).
STUCK_SPEED = 1e-5


def force_overshoot_percent(F: np.ndarray, F_d: np.ndarray) -> float:
    """Peak of F above its final set-point, in % of |F_d(end)|."""
    final = float(F_d[-1])
    if abs(final) < 1e-12:
        return float("nan")
    return float(max(0.0, (np.max(F) - final) / abs(final) * 100.0))


def settling_time(
    t: np.ndarray,
    F: np.ndarray,
    F_d: np.ndarray,
    band: float = SETTLING_BAND,
    scale: float | None = None,
):
    """First time after which |F − F_d| stays within ``band``·scale [s]; None if never.

    ``scale`` defaults to |F_d(end)|; for a position give the stroke |x_d(end) − x_d(0)|.
    """
    tolerance = band * (abs(float(F_d[-1])) if scale is None else abs(float(scale)))
    outside = np.abs(F - F_d) > tolerance
    if outside[-1]:
        return None
    if not outside.any():
        return float(t[0])
    last_outside = int(np.flatnonzero(outside)[-1])
    return float(t[last_outside + 1])


def tangential_position_error(
    x: np.ndarray, x_d: np.ndarray, normal_task: np.ndarray, axes: list[str] | None = None
) -> np.ndarray:
    """The task error x − x_d without its component along the surface normal, (N, m).

    ``normal_task`` is the normal in task coordinates, one for all rows (m,) or one per row
    (N, m): the local normal at each row's contact point measures the error along a curved
    surface (in its tangent plane there). With ``axes`` the error is :func:`task_error`
    (orientation rows through the SO(3) log).
    """
    error = x - x_d if axes is None else task_error(axes, x, x_d)
    normal_task = np.asarray(normal_task, dtype=float)
    norm = np.linalg.norm(normal_task, axis=-1, keepdims=True)
    unit = np.divide(normal_task, norm, out=np.zeros_like(normal_task), where=norm >= 1e-12)
    return error - np.sum(error * unit, axis=-1, keepdims=True) * unit


def tool_tilt_deg(
    x: np.ndarray,
    axes: list[str],
    orientation_origin: np.ndarray,
    tool_axis: np.ndarray,
    normal_inward: np.ndarray,
) -> np.ndarray:
    """Angle of the tool axis to the inward surface normal on each row [deg], (N,).

    Parameters
    ----------
    x : task coordinates with rx, ry, rz (rotation vectors from ``orientation_origin``).
    axes : task axis names.
    orientation_origin : R_o of the task space, shape (3, 3).
    tool_axis : the tool axis in the task frame, unit, shape (3,).
    normal_inward : inward unit normal at each row's contact point, world, (N, 3).
    """
    columns = [list(axes).index(axis) for axis in ("rx", "ry", "rz")]
    phi = np.ascontiguousarray(x[:, columns])
    rotation = np.empty((3, 3))
    angles = np.empty(len(phi))
    for row, vector in enumerate(phi):
        exp3_into(vector, rotation)
        axis_world = rotation @ (orientation_origin @ tool_axis)
        cosine = float(np.clip(axis_world @ normal_inward[row], -1.0, 1.0))
        angles[row] = np.degrees(
            np.arctan2(np.linalg.norm(np.cross(axis_world, normal_inward[row])), cosine)
        )
    return angles


def torque_total_variation_rate(t: np.ndarray, tau: np.ndarray, after: float) -> np.ndarray:
    """Σ_k |τ_{k+1} − τ_k| over t > ``after``, divided by that duration [N·m/s], per joint."""
    mask = t > after
    if mask.sum() < 2:
        return np.full(tau.shape[1], np.nan)
    window = tau[mask]
    duration = float(t[mask][-1] - t[mask][0])
    return np.sum(np.abs(np.diff(window, axis=0)), axis=0) / duration


def joint_limit_violation(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Largest excursion of each joint outside [lower, upper] over the run [rad], (n,); 0 inside."""
    below = np.max(lower - q, axis=0, initial=0.0)
    above = np.max(q - upper, axis=0, initial=0.0)
    return np.maximum(np.maximum(below, above), 0.0)


def null_space_posture_at(
    robot: RobotModel, task: TaskSpace, q: np.ndarray, q_d: np.ndarray, rows: np.ndarray
) -> np.ndarray:
    """J⁻(q)(q − q_d) with the true model's J⁻ = I − J⁺J on the log ``rows`` [rad], (rows, n).

    The part of the posture error that the task does not fix: the self-motion the J⁻ s_q
    term of eq. (16) must hold.
    """
    zeros = np.zeros(robot.nq)
    vectors = np.empty((len(rows), robot.nq))
    for i, row in enumerate(rows):
        J = RobotState(robot, task, q[row], zeros).J
        J_minus = np.eye(robot.nq) - np.linalg.pinv(J) @ J
        vectors[i] = J_minus @ (q[row] - q_d[row])
    return vectors


def null_space_posture_vectors(
    robot: RobotModel, task: TaskSpace, q: np.ndarray, q_d: np.ndarray, samples: int = 1000
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`null_space_posture_at` on about ``samples`` log rows: the rows and the vectors."""
    rows = np.unique(np.r_[np.arange(0, len(q), max(len(q) // samples, 1)), len(q) - 1])
    return rows, null_space_posture_at(robot, task, q, q_d, rows)


def null_space_posture_error(
    robot: RobotModel, task: TaskSpace, q: np.ndarray, q_d: np.ndarray, samples: int = 1000
) -> tuple[np.ndarray, np.ndarray]:
    """‖J⁻(q)(q − q_d)‖ on about ``samples`` log rows (:func:`null_space_posture_vectors`).

    Returns the row indices and the errors [rad].
    """
    rows, vectors = null_space_posture_vectors(robot, task, q, q_d, samples)
    return rows, np.linalg.norm(vectors, axis=1)


def _schmitt_rises(signal: np.ndarray, low: float, high: float) -> np.ndarray:
    """Indices where ``signal`` rises through ``high`` after a visit below ``low``: its cycles."""
    rises, below = [], False
    for index, value in enumerate(signal):
        if value < low:
            below = True
        elif value > high and below:
            rises.append(index)
            below = False
    return np.array(rises, dtype=int)


def stick_slip_metrics(
    t: np.ndarray, F: np.ndarray, F_d: np.ndarray, v: np.ndarray
) -> dict[str, Any]:
    """How the force and the joints stick and slip over the second half of a run.

    ``stick_slip_force_range_N``: [min, max] of the true force F in the window;
    ``stick_slip_amplitude_N``: half the peak-to-peak of F − F_d there;
    ``stick_slip_frequency_Hz``: cycles of F − F_d per second, a cycle being a rise through
    mean + a/2 after a fall below mean − a/2 (a the amplitude; hysteresis so that noise does
    not count): (k − 1) over the time from the first to the k-th rise, or k per window when
    k < 2; ``joint_stuck_fraction``: per joint, the share of control steps with
    |q̇_j| ≤ :data:`STUCK_SPEED`; ``joint_breakaway_rate_Hz``: per joint, how often it goes
    from stuck to moving per second. A joint that holds still by design (a pose held on the
    surface) is stuck 100 % of the time and breaks away at 0 Hz.

    Parameters
    ----------
    t : times [s], (N,).
    F, F_d : true and desired force along the normal [N], (N,).
    v : joint velocities [rad/s], (N, n).
    """
    window = t >= t[0] + 0.5 * (t[-1] - t[0])
    duration = float(t[window][-1] - t[window][0]) if window.sum() > 1 else 0.0
    error = F[window] - F_d[window]
    amplitude = 0.5 * float(np.ptp(error)) if error.size else 0.0
    centre = float(np.mean(error)) if error.size else 0.0
    rises = _schmitt_rises(error, centre - 0.5 * amplitude, centre + 0.5 * amplitude)
    times = t[window][rises]
    if amplitude <= 0 or duration <= 0:
        frequency = 0.0
    elif rises.size >= 2:
        frequency = (rises.size - 1) / float(times[-1] - times[0])
    else:
        frequency = rises.size / duration
    stuck = np.abs(v[window]) <= STUCK_SPEED
    breakaways = np.sum(stuck[:-1] & ~stuck[1:], axis=0)
    return {
        "stick_slip_window_start_s": float(t[window][0]),
        "stick_slip_force_range_N": [float(np.min(F[window])), float(np.max(F[window]))],
        "stick_slip_amplitude_N": amplitude,
        "stick_slip_frequency_Hz": frequency,
        "joint_stuck_fraction": [float(value) for value in np.mean(stuck, axis=0)],
        "joint_breakaway_rate_Hz": [
            float(count / duration) if duration > 0 else 0.0 for count in breakaways
        ],
    }


def arm_metrics(
    arrays: dict[str, np.ndarray], robot: RobotModel, task: TaskSpace
) -> dict[str, Any]:
    """Metrics of the arm itself: posture (null space), joint limits, torque saturation.

    ``null_space_posture_error_*`` (‖J⁻(q − q_d)‖, final and largest) and
    ``null_space_posture_drift_rad_per_min`` (how fast J⁻(q − q_d) walks over the last half
    of the run, between instants where the references repeat,
    :func:`~afsmc_pin.experiments.runs.posture_drift.posture_drift`; with
    ``null_space_posture_drift_method``, ``_start_s`` and ``_period_s``) are None when
    n ≤ m (no self-motion); the drift is None too when the references neither repeat nor
    hold over the last half (method ``not measured``). Joint limits are
    the true model's; ``torque_saturated_fraction`` is the fraction of control steps at
    which any joint's torque was clipped at its effort limit (0 with ``torque_limits: none``)
    and ``torque_saturated_joints`` names the joints clipped at least once. Then
    :func:`stick_slip_metrics`.
    """
    q = arrays["q"]
    violation = joint_limit_violation(q, robot.lower_position_limit, robot.upper_position_limit)
    metrics: dict[str, Any] = {
        "null_space_posture_error_final_rad": None,
        "null_space_posture_error_max_rad": None,
        "null_space_posture_drift_rad_per_min": None,
        "null_space_posture_drift_method": None,
        "null_space_posture_drift_start_s": None,
        "null_space_posture_drift_period_s": None,
    }
    if robot.nq > task.m:
        rows, vectors = null_space_posture_vectors(robot, task, q, arrays["q_d"])
        errors = np.linalg.norm(vectors, axis=1)
        metrics["null_space_posture_error_final_rad"] = float(errors[-1])
        metrics["null_space_posture_error_max_rad"] = float(np.max(errors))
        if all(name in arrays for name in ("t", "x_d", "F_d")):  # the drift's references
            reference = reference_state(arrays["x_d"], arrays["F_d"], arrays["q_d"])
            drift = posture_drift(
                arrays["t"],
                reference,
                lambda at: null_space_posture_at(robot, task, q, arrays["q_d"], at),
            )
            metrics["null_space_posture_drift_rad_per_min"] = drift.rate
            metrics["null_space_posture_drift_method"] = drift.method
            metrics["null_space_posture_drift_start_s"] = drift.start
            metrics["null_space_posture_drift_period_s"] = drift.period
    metrics["joint_limit_violation_max_rad"] = float(np.max(violation))
    metrics["joint_limit_violations"] = [
        name for name, value in zip(robot.joint_names, violation, strict=True) if value > 0
    ]
    saturated = arrays["saturated"]
    metrics["torque_saturated_fraction"] = float(np.mean(np.any(saturated, axis=1)))
    metrics["torque_saturated_joints"] = [
        name
        for name, clipped in zip(robot.joint_names, np.any(saturated, axis=0), strict=True)
        if clipped
    ]
    if all(name in arrays for name in ("t", "F", "F_d", "v")) and arrays["t"].size:
        metrics.update(
            stick_slip_metrics(arrays["t"], arrays["F"][:, 0], arrays["F_d"][:, 0], arrays["v"])
        )
    return metrics


def run_warnings(metrics: dict[str, Any], max_saturated_fraction: float) -> list[str]:
    """What a run's metrics say went wrong although it may have completed, one line each.

    Parameters
    ----------
    metrics : the run's metrics (:func:`compute_metrics` and :func:`arm_metrics`).
    max_saturated_fraction : the share of control steps with a clipped torque beyond which
        a run is reported (``simulation.max_saturated_fraction``).
    """
    warnings = []
    if metrics.get("first_contact_time_s", 0.0) is None:
        warnings.append(
            "the tool never touched the surface (check environment.surface, initial and "
            "references.position)"
        )
    fraction = metrics.get("torque_saturated_fraction") or 0.0
    if fraction > max_saturated_fraction:
        warnings.append(
            f"torque clipped at the URDF effort limits in {100 * fraction:.3g} % of the "
            f"control steps, more than simulation.max_saturated_fraction = "
            f"{100 * max_saturated_fraction:g} % (joints: "
            f"{', '.join(metrics.get('torque_saturated_joints', []))}): the controller "
            "asks for more than the arm has"
        )
    elif fraction > 0:
        warnings.append(
            f"torque clipped at the URDF effort limits in {100 * fraction:.3g} % of the "
            f"control steps (joints: {', '.join(metrics.get('torque_saturated_joints', []))})"
        )
    if metrics.get("joint_limit_violations"):
        warnings.append(
            f"joints left their URDF range by up to {metrics['joint_limit_violation_max_rad']:.3g}"
            f" rad: {', '.join(metrics['joint_limit_violations'])}"
        )
    return warnings


def first_contact_time(t: np.ndarray, in_contact: np.ndarray) -> float | None:
    """The first logged time [s] with the environment pushing, or None if it never did."""
    touching = np.flatnonzero(in_contact)
    return float(t[touching[0]]) if touching.size else None


def _finite_or_none(value: float) -> float | None:
    """A metric value for JSON: None where it is undefined (NaN), e.g. a run shorter than 0.1 s."""
    return float(value) if np.isfinite(value) else None


def compute_metrics(
    arrays: dict[str, np.ndarray],
    axes: list[str],
    normal_task: np.ndarray,
    contact_loss_time: float | None,
    wall_time: float,
    status: str,
    criteria: TaskCriteria | None = None,
    tilt_error_deg: np.ndarray | None = None,
    compile_time: float = 0.0,
    build_compile_time: float = 0.0,
) -> dict[str, Any]:
    """All metrics of a run, as JSON-ready values, the task verdict first.

    Force metrics use the TRUE contact force ``F``; the error of the force the controller
    measured (``F_measured``: with sensor noise) is reported beside it
    (``force_steady_mean_abs_error_measured_N``).

    Parameters
    ----------
    arrays : the log (see :data:`afsmc_pin.simulation.log.LOG_FIELDS`).
    axes : task axis names.
    normal_task : true surface normal in task coordinates (removed from position errors),
        (m,) or one per row (N, m) (see :func:`tangential_position_error`).
    contact_loss_time : time contact was lost [s] or None.
    wall_time : wall-clock duration of the simulation [s], compiling included.
    status : how the run ended.
    criteria : the task criteria of the verdict (default: :class:`TaskCriteria` ()).
    tilt_error_deg : per row, |tool tilt to the inward normal − the tilt wanted| [deg], for
        a path whose tool follows the normal (judged by ``task.tilt_tolerance``), NaN while
        the tool turns onto the normal at the start; else None.
    compile_time : the part of ``wall_time`` numba spent compiling kernels [s] (a first
        run on a machine); ``wall_time_per_simulated_second`` leaves it out.
    build_compile_time : what numba spent compiling while the experiment was built [s],
        before the simulation's clock (the kernels a controller and a plant load at
        construction); the run's compile in all is the sum of the two.
    """
    criteria = criteria or TaskCriteria()
    if "t" not in arrays or arrays["t"].size == 0:  # stopped before its first row was logged
        verdict = judge_task({}, axes, np.zeros((0, len(axes))), status, criteria)
        return {
            **verdict.as_metrics(),
            "status": status,
            "contact_loss_time_s": contact_loss_time,
            "wall_time_s": float(wall_time),
            "compile_time_s": float(compile_time),
            "build_compile_time_s": float(build_compile_time),
            "simulated_time_s": 0.0,
        }
    t = arrays["t"]
    F, F_d = arrays["F"][:, 0], arrays["F_d"][:, 0]
    tau = arrays["tau"]
    simulated = float(t[-1]) if t.size else 0.0
    # A run that stopped early ends wherever its references were (a force ramp half-way):
    # overshoot and settling relative to that are meaningless, so they are null.
    finished = status == "completed"
    steady = t >= simulated - STEADY_WINDOW
    position_error = tangential_position_error(arrays["x"], arrays["x_d"], normal_task, axes)
    late = t >= POSITION_AFTER
    tv = torque_total_variation_rate(t, tau, TORQUE_TV_AFTER)
    verdict = judge_task(arrays, axes, position_error, status, criteria, tilt_error_deg)
    orientation_error = orientation_error_deg(axes, position_error)
    F_measured = arrays.get("F_measured", arrays["F"])[:, 0]
    return {
        **verdict.as_metrics(),
        "status": status,
        "force_overshoot_percent": (
            _finite_or_none(force_overshoot_percent(F, F_d)) if finished else None
        ),
        "force_settling_time_s": settling_time(t, F, F_d) if finished else None,
        "force_steady_mean_abs_error_N": float(np.mean(np.abs(F - F_d)[steady])),
        "force_steady_mean_abs_error_measured_N": float(np.mean(np.abs(F_measured - F_d)[steady])),
        "force_final_N": float(F[-1]),
        "force_desired_final_N": float(F_d[-1]),
        "tool_tilt_error_max_deg": (
            None
            if tilt_error_deg is None or np.all(np.isnan(tilt_error_deg))
            else float(np.nanmax(tilt_error_deg))
        ),
        "force_max_N": float(np.max(F)),
        "position_max_abs_error_after_3s_m": {
            axis: (float(np.max(np.abs(position_error[late, i]))) if late.any() else None)
            for i, axis in enumerate(axes)
        },
        "orientation_error_max_after_3s_deg": (
            float(np.max(orientation_error[late]))
            if orientation_error is not None and late.any()
            else None
        ),
        "torque_max_abs_Nm": [float(value) for value in np.max(np.abs(tau), axis=0)],
        "torque_total_variation_after_0.1s_Nm_per_s": [_finite_or_none(value) for value in tv],
        "first_contact_time_s": first_contact_time(t, arrays["in_contact"]),
        "contact_loss_time_s": contact_loss_time,
        "wall_time_s": float(wall_time),
        "compile_time_s": float(compile_time),
        "build_compile_time_s": float(build_compile_time),
        "simulated_time_s": simulated,
        "wall_time_per_simulated_second": (
            float((wall_time - compile_time) / simulated) if simulated > 0 else None
        ),
    }


def event_metrics(
    arrays: dict[str, np.ndarray], events: list[dict[str, Any]], band: float = RECOVERY_BAND
) -> list[dict[str, Any]]:
    """What each scheduled event did to the true force: error peak and recovery time.

    The window of an event runs from its start to the start of the next event that starts
    later (or the end of the run). In it, ``force_error_peak_N`` is max |F − F_d| and
    ``recovery_time_s`` the time from the event's start after which |F − F_d| stays within
    ``band`` · |F_d| up to the end of the window (None if it never does; 0 if it never
    leaves the band). F is the true contact force (the log's ``F``; a sensor fault changes
    only ``F_measured``).

    Parameters
    ----------
    arrays : the log.
    events : the records of ``meta['events']`` (``type``, ``start``, ``end`` [s], ...).
    band : recovery band relative to |F_d|.
    """
    t = arrays["t"]
    F = arrays["F"][:, 0]
    error = np.abs(F - arrays["F_d"][:, 0])
    tolerance = band * np.abs(arrays["F_d"][:, 0])
    starts = sorted({float(event["start"]) for event in events})
    results = []
    for event in events:
        start = float(event["start"])
        later = [s for s in starts if s > start]
        stop = later[0] if later else np.inf
        window = (t >= start - 1e-9) & (t < stop - 1e-9)
        result: dict[str, Any] = {
            "type": event["type"],
            "start_s": start,
            "end_s": event.get("end"),
            "force_error_peak_N": None,
            "recovery_time_s": None,
        }
        if window.any():
            times, outside = t[window], error[window] > tolerance[window]
            result["force_error_peak_N"] = float(np.max(error[window]))
            if not outside.any():
                result["recovery_time_s"] = 0.0
            elif not outside[-1]:
                last = int(np.flatnonzero(outside)[-1])
                result["recovery_time_s"] = round(float(times[last + 1] - start), 9)
        results.append(result)
    return results
