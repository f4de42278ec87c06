"""``afsmc-pin inspect``: what a config will run, before it runs."""

from __future__ import annotations

import argparse
from typing import Any

from afsmc_pin.commands.common import add_config_arguments

#: σ_min(J) below this is reported as near a singularity [task units].
NEAR_SINGULAR = 0.05
#: A tool deeper than this inside the surface at t = 0 is reported [m].
START_PENETRATION = 1e-3
#: A tool farther than this from the surface at t = 0 (along its normal) is reported [m]:
#: the force loop then closes the gap at its own speed and hits the surface (a run with a
#: 16 cm gap hit a table at 1.84 s with 63.7 N, 537 % overshoot).
START_GAP = 5e-3
#: A velocity-loop mode slower than this many times λ is reported (measured: a mode at
#: 0.25 λ made AFSMC's force oscillate off the table on an xArm 7; at ≥ 2.5 λ every arm
#: config of ``configs/arms/`` passes its acceptance).
SLOW_MODE_RATIO = 2.0
#: A joint closer than this fraction of its range to a limit is reported.
NEAR_LIMIT_FRACTION = 0.05
#: Joints whose share of J_linᵀ d̂ F_d is below this fraction of the largest are not listed
#: in the joint-friction warning (they barely carry the force).
FORCE_JOINT_FRACTION = 0.1


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``inspect``."""
    parser = subparsers.add_parser(
        "inspect",
        help="print what an experiment will run: q0, task pose, Jacobian, derived gains",
        description="Build the experiment of CONFIG (nothing is simulated) and print the "
        "solved initial joints and task pose, the tool's orientation in the world (rotation, "
        "tool axis) and its distance to the surface along the normal, the singular values of "
        "the controller's task Jacobian, the inertia along the force direction and the "
        "contact frequency, the controller's gains as they will run (derived from its model "
        "where the config gives none), the torque and joint limits, the plant's joint "
        "friction against the torque the force needs, and warnings: near a singularity, a "
        "joint near its limit, a control period too long for the contact, a tool far from "
        "the surface, effort limits of 0, joint friction that can hold the force out of its "
        "tolerance. Exit code 0, 2 for bad input.",
    )
    add_config_arguments(parser)
    return parser


def _vector(values: Any) -> str:
    import numpy as np

    return "[" + ", ".join(f"{value:.4g}" for value in np.atleast_1d(values)) + "]"


def main(args: argparse.Namespace) -> int:
    """Build the experiment and print its report."""
    import numpy as np

    from afsmc_pin.controllers.gains.model_gains import CONTACT_RESOLUTION, start_model
    from afsmc_pin.experiments.config import load_config
    from afsmc_pin.experiments.runs.build import build_experiment

    config, base_dir = load_config(args.config, args.overrides)
    experiment = build_experiment(config, base_dir)
    controller = experiment.controller
    robot = experiment.robot
    start = start_model(controller.context)
    contact_state = experiment.plant.contact_state(experiment.q0, experiment.v0)
    pose = (contact_state.position_world, contact_state.rotation_world)
    rotation = np.asarray(contact_state.rotation_world)
    surface = experiment.contact_model.surface
    distance = float(surface.signed_distance(contact_state.position_world))
    normal = surface.normal_at(contact_state.position_world)
    force_peak = _largest_force(experiment)
    # The torque the desired force needs at q0, joint by joint: J_linᵀ d̂ F_d.
    force_torque = contact_state.jacobian_linear.T @ (start.direction_world * force_peak)
    lines = [
        f"experiment '{config.name}': robot '{robot.name}', n = {robot.nq} joints "
        f"({', '.join(robot.joint_names)})",
        f"  task frame '{experiment.task.frame}', axes {', '.join(experiment.task.axes)} "
        f"(m = {experiment.task.m})",
        f"  q0 [rad]                      {_vector(experiment.q0)}",
        f"  task pose x0 [m, rad]         {_vector(experiment.task.coordinates(*pose))} "
        "(orientation relative to the start pose)",
        f"  tool rotation in world R0     {_vector(rotation[0])}",
        f"                                {_vector(rotation[1])}",
        f"                                {_vector(rotation[2])}",
        f"  tool axis z in world          {_vector(rotation[:, 2])} "
        f"(angle to -normal {_angle(rotation[:, 2], -normal):.3g} deg)",
        f"  tool to surface along normal  {1e3 * distance:.4g} mm "
        f"(> 0 in free space, < 0 inside; normal {_vector(normal)})",
        f"  sigma(J) at q0                {_vector(start.singular_values)}",
        f"  inertia along the force m_F   {start.force_direction_inertia:.4g} kg",
        f"  estimated stiffness k_hat     {start.stiffness:.4g} N/m",
        f"  contact frequency w_c         {start.contact_frequency:.4g} rad/s "
        f"(w_c * period = {start.contact_frequency * start.period:.3g})",
        f"  joint inertia m_j [kg m^2]    {_vector(start.joint_inertia)}",
        f"  gravity torque G(q0) [N m]    {_vector(start.G)}",
        f"  effort limits [N m]           {_vector(robot.effort_limit)}",
        f"  joint friction F_s, F_c [N m] {_vector(robot.joint_friction.static)}, "
        f"{_vector(robot.joint_friction.coulomb)}",
        f"  force torque J^T d F_d [N m]  {_vector(force_torque)} (F_d = {force_peak:.4g} N)",
        f"  joint limits [rad]            lower {_vector(robot.lower_position_limit)}",
        f"                                upper {_vector(robot.upper_position_limit)}",
        f"controller '{experiment.controller_label}' as it will run "
        "(gains not in the config derived from the model at q0):",
    ]
    for key, value in experiment.controller_section.items():
        lines.extend(_parameter_lines(key, value, experiment.task.axes))
    modes = _free_direction_modes(controller, start)
    if modes is not None:
        lines.append(
            f"  free-direction modes [rad/s]  {_vector(modes)} (sqrt(mu) of K_f phi = mu "
            "Lambda_f phi at q0, the contact holding d)"
        )
    warnings = []
    sigma_min = float(start.singular_values[-1])
    if sigma_min < NEAR_SINGULAR:
        warnings.append(
            f"near a singularity: sigma_min(J) = {sigma_min:.3g} < {NEAR_SINGULAR} (J+ is "
            "damped there; the task may not be reachable in every direction)"
        )
    lower, upper = robot.lower_position_limit, robot.upper_position_limit
    bounded = np.isfinite(lower) & np.isfinite(upper)
    margin = NEAR_LIMIT_FRACTION * (upper - lower)
    for j in np.flatnonzero(bounded):
        q = experiment.q0[j]
        if q < lower[j] + margin[j] or q > upper[j] - margin[j]:
            warnings.append(
                f"joint {robot.joint_names[j]} at {q:.4g} rad is within "
                f"{100 * NEAR_LIMIT_FRACTION:g} % of its range [{lower[j]:.4g}, {upper[j]:.4g}]"
            )
    contact = contact_state.contact
    if contact.penetration > START_PENETRATION:
        warnings.append(
            f"the tool starts {1e3 * contact.penetration:.3g} mm inside the surface "
            f"({float(np.linalg.norm(contact.force_on_environment)):.3g} N at t = 0): move "
            "environment.surface to the tool (task pose x0 above) or set initial.task_position"
        )
    if distance > START_GAP:
        warnings.append(
            f"the tool starts {1e3 * distance:.3g} mm from the surface (along its normal; more "
            f"than {1e3 * START_GAP:g} mm): the force loop closes that gap at its own speed "
            "and hits the surface; move environment.surface to the tool (its point to the "
            "task pose x0 above) or set initial.task_position on the surface"
        )
    zero_effort = [
        name for name, limit in zip(robot.joint_names, robot.effort_limit, strict=True)
        if not limit > 0
    ]  # fmt: skip
    if zero_effort:
        warnings.append(
            f"effort limits are 0 (none given in the URDF) for {', '.join(zero_effort)}: "
            "simulation.torque_limits: urdf is refused, and a real drive's limits are unknown"
        )
    slowest = _slowest_velocity_mode(controller, start)
    lam = getattr(getattr(controller, "params", None), "lam", None)
    if slowest is not None and lam is not None and slowest < SLOW_MODE_RATIO * lam:
        warnings.append(
            f"the slowest mode of the velocity loop is {slowest:.3g} 1/s < {SLOW_MODE_RATIO:g} "
            f"lambda = {SLOW_MODE_RATIO * lam:.3g} 1/s: per-joint gains barely move a "
            "coupled mode (two joint axes nearly aligned?); let the law derive its gains or "
            "set controller.coordinates=inertia, lower controller.bandwidth or start from "
            "another posture"
        )
    if start.contact_frequency * start.period > CONTACT_RESOLUTION:
        warnings.append(
            f"period {start.period:g} s is too long for the contact: w_c * period = "
            f"{start.contact_frequency * start.period:.3g} > {CONTACT_RESOLUTION} (shorten "
            "controller.period or lower estimates.stiffness)"
        )
    friction_warning = _joint_friction_warning(experiment, force_torque, force_peak)
    if friction_warning:
        warnings.append(friction_warning)
    holding = np.abs(start.G) > robot.effort_limit
    if np.any(holding & (robot.effort_limit > 0)):
        warnings.append("gravity at q0 exceeds the effort limit of some joints")
    lines.extend(f"warning: {warning}" for warning in warnings)
    if not warnings:
        lines.append("no warnings")
    print("\n".join(lines))
    return 0


def _largest_force(experiment: Any) -> float:
    """The largest |F_d| over the run [N], sampled at 1001 instants."""
    import numpy as np

    force = experiment.references.force
    times = np.linspace(0.0, experiment.config.simulation.duration, 1001)
    return float(max(abs(float(force.sample(float(t)).value[0])) for t in times))


def _joint_friction_warning(experiment: Any, force_torque: Any, force_peak: float) -> str:
    """A warning when the plant's joint friction alone can hold the force out of tolerance.

    Joint j meets the force through τ_F,j = (J_linᵀ d̂)_j F_d. With every joint stuck the
    force can move only by moving some joint, and the cheapest one needs its static
    friction: the friction holds the force anywhere within ±ΔF, ΔF = min_j F_s,j / |J_d,j|
    (J_d,j = τ_F,j / F_d). Warned when ΔF exceeds the task's force tolerance (stick-slip of
    that size, unless the controller knows and compensates); the text lists F_s,j / |τ_F,j|
    of the joints that carry at least :data:`FORCE_JOINT_FRACTION` of the largest τ_F,j.
    """
    import numpy as np

    from afsmc_pin.experiments.runs.verdict import FORCE_TOLERANCE_MIN, FORCE_TOLERANCE_RELATIVE

    robot = experiment.robot
    static = robot.joint_friction.static
    lever = np.abs(force_torque) / force_peak if force_peak > 0 else np.zeros(robot.nq)
    if not np.any(static > 0) or not np.any(lever > 0):
        return ""
    band = float(np.min(np.where(lever > 0, static / np.where(lever > 0, lever, 1.0), np.inf)))
    tolerance = experiment.config.task.force_tolerance or max(
        FORCE_TOLERANCE_MIN, FORCE_TOLERANCE_RELATIVE * force_peak
    )
    if band <= tolerance:
        return ""
    carrying = np.flatnonzero(lever >= FORCE_JOINT_FRACTION * lever.max())
    shares = ", ".join(
        f"{robot.joint_names[j]} {100 * static[j] / abs(force_torque[j]):.0f} %" for j in carrying
    )
    known = bool(np.any(experiment.estimated_robot.joint_friction.coulomb > 0))
    compensated = bool(experiment.controller_section.get("friction_compensation"))
    if compensated and known:
        advice = "the controller compensates its model's friction"
    elif known:
        advice = "set controller.friction_compensation"
    else:
        advice = "state it in estimates.robot.friction and set controller.friction_compensation"
    return (
        f"joint friction is a large part of the torque the force needs (F_s / |J^T d F_d|: "
        f"{shares}): stuck joints hold the force anywhere within +-{band:.3g} N of F_d "
        f"(min_j F_s,j / |J_d,j|), more than the task's force tolerance {tolerance:.3g} N; "
        f"expect stick-slip ({advice})"
    )


def _angle(a: Any, b: Any) -> float:
    """Angle between two vectors [deg]."""
    import numpy as np

    cosine = float(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b)))
    return float(np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0))))


def _slowest_velocity_mode(controller: Any, start: Any) -> float | None:
    """Smallest eigenvalue of M̂⁻¹ D [1/s], D a sliding-mode law's damping of s, or None.

    D is the law's ``joint_damping``: T diag(K_P) Tᵀ (AFSMC), T diag(K_D) Tᵀ (the ideal law,
    SMC), T the law's coordinates (:mod:`~afsmc_pin.controllers.sliding_mode.law_coordinates`).
    """
    from afsmc_pin.controllers.gains.model_gains import smallest_rate

    damping = getattr(controller, "joint_damping", None)
    if damping is None:
        return None
    return smallest_rate(start.M, damping)


def _parameter_lines(key: str, value: Any, axes: Any) -> list[str]:
    """One parameter's report lines: a task-space gain matrix row by row, named by axis."""
    rows = len(axes)
    matrix = (
        isinstance(value, (list, tuple))
        and len(value) == rows
        and all(isinstance(row, (list, tuple)) and len(row) == rows for row in value)
    )
    if not matrix:
        return [f"  {key:28s}  {_format(value)}"]
    return [
        f"  {key if i == 0 else '':28s}  {axis:>2s} {_vector(row)}"
        for i, (axis, row) in enumerate(zip(axes, value, strict=True))
    ]


def _free_direction_modes(controller: Any, start: Any) -> Any:
    """√μ of K_f φ = μ Λ_f φ on the free directions at q0 [rad/s], or None.

    K the task-space law's spring (``position_stiffness`` of the hybrid law, ``stiffness``
    of the impedance law), K_f = Bᵀ K B and Λ_f = Bᵀ Λ̂ B, B an orthonormal basis of the
    directions across d̂ (:func:`~afsmc_pin.controllers.gains.model_gains.task_space_gains`).
    """
    import numpy as np

    from afsmc_pin.controllers.gains.model_gains import generalised_rates
    from afsmc_pin.controllers.task_space.task_space_controller import TaskSpaceController

    if not isinstance(controller, TaskSpaceController):
        return None
    stiffness = getattr(controller, "position_stiffness", getattr(controller, "stiffness", None))
    if stiffness is None or np.ndim(stiffness) != 2:
        return None
    d = start.direction_task
    values, vectors = np.linalg.eigh(np.eye(len(d)) - np.outer(d, d))
    basis = vectors[:, values > 0.5]
    try:
        mu = generalised_rates(basis.T @ start.Lambda @ basis, basis.T @ stiffness @ basis)
    except np.linalg.LinAlgError:
        return None
    return np.sqrt(np.clip(mu, 0.0, None))


def _format(value: Any) -> str:
    """A parameter for the report: numbers and (nested) lists of numbers compactly."""
    if (
        isinstance(value, (list, tuple))
        and value
        and all(isinstance(item, (list, tuple)) for item in value)
    ):
        return "[" + ", ".join(_format(item) for item in value) + "]"
    if isinstance(value, (list, tuple)) and all(
        isinstance(item, (int, float)) and not isinstance(item, bool) for item in value
    ):
        return _vector(value)
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)
