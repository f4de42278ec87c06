"""Build the objects of one experiment from its validated config."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from afsmc_pin.contacts.contact_model import ContactModel
from afsmc_pin.contacts.friction import build_contact_model
from afsmc_pin.contacts.surface import SURFACES, Surface
from afsmc_pin.controllers.controller import (
    CONTROLLERS,
    Controller,
    ControllerContext,
    ControllerParams,
)
from afsmc_pin.controllers.environment_estimate import EnvironmentEstimate
from afsmc_pin.controllers.online_environment_estimate import OnlineEnvironmentEstimate
from afsmc_pin.controllers.online_estimator import ESTIMATORS, EnvironmentPrior
from afsmc_pin.exceptions import AmbiguousFrame, ConfigError, DimensionError, FrameNotFound
from afsmc_pin.experiments.config import ExperimentConfig, RobotConfig, resolve_path
from afsmc_pin.references.reference import REFERENCES, Reference
from afsmc_pin.references.reference_set import ReferenceSet
from afsmc_pin.registry import build_plugin
from afsmc_pin.robot.estimated_model import estimated_robot
from afsmc_pin.robot.inverse_kinematics import solve_position_ik
from afsmc_pin.robot.joint_friction import apply_joint_dynamics
from afsmc_pin.robot.locked_joints import locked_positions
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.robot_state import RobotState
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.simulation.event_schedule import build_event_schedule
from afsmc_pin.simulation.plant import PLANTS, Plant
from afsmc_pin.simulation.reference_change import switch_references
from afsmc_pin.simulation.simulator import Simulator
from afsmc_pin.validation import as_vector, validate


@dataclass(frozen=True)
class Experiment:
    """Everything one run needs, built from a config.

    Attributes
    ----------
    config : the validated config.
    robot, task : the true robot and its task space (the plant's).
    contact_model : the true environment.
    estimated_robot, estimated_task : the controller's robot model and task space.
    environment_estimate : the controller's surface and stiffness.
    references : desired force, position, posture.
    controller : the controller.
    plant : true robot + environment.
    simulator : the loop.
    q0, v0 : initial state [rad], [rad/s].
    controller_label : the label the controller was built from (see
        :func:`controller_section`).
    controller_section : the controller's section as run: ``type`` and every parameter,
        defaults filled in.
    """

    config: ExperimentConfig
    robot: RobotModel
    task: TaskSpace
    contact_model: ContactModel
    estimated_robot: RobotModel
    estimated_task: TaskSpace
    environment_estimate: EnvironmentEstimate
    references: ReferenceSet
    controller: Controller
    plant: Plant
    simulator: Simulator
    q0: np.ndarray
    v0: np.ndarray
    controller_label: str = ""
    controller_section: Mapping[str, Any] = field(default_factory=dict)


def load_robot(config: RobotConfig, base_dir: Path) -> RobotModel:
    """Load the true robot: a URDF path (relative to ``base_dir``) or an example-robot-data name.

    The joints of ``robot.locked_joints`` are made fixed; ``robot.friction`` and
    ``robot.armature`` change the URDF's joint dynamics.
    """
    gravity = None if config.gravity is None else np.array(config.gravity)
    locked = locked_positions(config.locked_joints)
    if config.example_robot_data is not None:
        robot = RobotModel.from_example_robot_data(config.example_robot_data, gravity, locked)
    else:
        urdf = str(config.urdf)  # RobotConfig guarantees exactly one source
        path = resolve_path(urdf, base_dir, "robot.urdf")
        package_dirs = tuple(
            resolve_path(directory, base_dir, "robot.package_dirs")
            for directory in config.package_dirs
        )
        robot = RobotModel.from_urdf(path, package_dirs or (path.parent,), gravity, locked)
    apply_joint_dynamics(robot, **dict(config.friction), armature=config.armature, key="robot")
    return robot


def controller_section(config: ExperimentConfig, label: str | None = None) -> dict[str, Any]:
    """The section of the controller labelled ``label`` (default: ``controller.type``).

    It is ``controllers.<label>`` (if the config has that entry; its ``type`` defaults to
    the label) updated by every key of ``controller`` except ``type``. So ``--set
    controller.type=smc2`` runs SMC2 with ``controllers.smc2`` (or SMC2's defaults), the
    keys under ``controller`` win over the entry (``--set controller.K_P0=150``), and
    ``controller.period`` applies to every controller ``afsmc-pin compare`` runs.
    """
    if label is None:
        if "type" not in config.controller:
            raise ConfigError(
                "controller.type", f"missing (known: {', '.join(CONTROLLERS.names())})"
            )
        label = str(config.controller["type"])
    section = {"type": label, **config.controllers.get(label, {})}
    section.update((key, value) for key, value in config.controller.items() if key != "type")
    return section


def check_controller_entries(config: ExperimentConfig) -> None:
    """Validate every ``controllers.<label>`` entry, the ones this run does not use included.

    Otherwise a misspelt key in an entry that ``afsmc-pin run`` does not build would pass
    unnoticed until ``afsmc-pin compare`` or ``--set controller.type=<label>`` reaches it.
    An entry passes if it is valid on its own or with the keys under ``controller`` that its
    controller has merged in (as :func:`controller_section` does): those keys are meant for
    the controller that runs and are checked against it (:func:`build_controller`).
    """
    for label, entry in config.controllers.items():
        key = f"controllers.{label}"
        type_key = f"{key}.type" if "type" in entry else key
        cls = CONTROLLERS.get(str(entry.get("type", label)), type_key)
        fields = cls.Params.model_fields
        known = set(fields) | {f.alias for f in fields.values() if f.alias is not None}
        section = {k: v for k, v in entry.items() if k != "type"}
        shared = {k: v for k, v in config.controller.items() if k in known}
        try:
            validate(cls.Params, {**section, **shared}, key)
        except ConfigError:
            validate(cls.Params, section, key)


def build_controller(
    config: ExperimentConfig,
    robot: RobotModel,
    task: TaskSpace,
    environment: EnvironmentEstimate,
    references: ReferenceSet,
    label: str | None = None,
    initial_q: np.ndarray | None = None,
) -> tuple[Controller, dict[str, Any]]:
    """Validate the section of controller ``label`` (see :func:`controller_section`), build it.

    A bad key that comes from the ``controllers.<label>`` entry is reported under that name.
    Gains the section leaves out are derived from the estimated model at ``initial_q``.
    Returns the controller and its section as run (every parameter, defaults and derived
    gains filled in).
    """
    params = controller_section(config, label)
    label = label if label is not None else str(config.controller["type"])
    from_entry = "type" in config.controllers.get(label, {})
    type_key = f"controllers.{label}.type" if from_entry else "controller.type"
    type_name = str(params.pop("type"))
    cls = CONTROLLERS.get(type_name, type_key)
    try:
        validated = validate(cls.Params, params, "controller")
    except ConfigError as error:
        leaf = error.key.split(".")[1] if error.key.count(".") else ""
        if leaf in config.controller or leaf not in config.controllers.get(label, {}):
            raise
        entry = f"controllers.{label}"
        message = error.message.replace("'controller'", f"'{entry}'")
        raise ConfigError(entry + error.key.removeprefix("controller"), message) from None
    if not isinstance(validated, ControllerParams):
        raise ConfigError(
            "controller.type", f"{cls.__name__}.Params must derive from ControllerParams"
        )
    context = ControllerContext(
        robot, task, environment, references, validated.period, config.sensing, initial_q
    )
    controller = cls.from_params(validated, context=context)
    as_run = getattr(controller, "params", validated)
    section = {"type": type_name, **as_run.model_dump(mode="json", by_alias=True)}
    return controller, section


def build_references(
    config: ExperimentConfig,
    x0: np.ndarray,
    q0: np.ndarray,
    m: int,
    n: int,
    **position_context: Any,
) -> ReferenceSet:
    """Force (l = 1, starts at 0 N), position (m, starts at x0) and posture (n, starts at q0).

    ``position_context`` (``task``, ``surface``: the controller's estimated surface,
    ``position_world``: the start point) goes to the position reference: paths on a surface
    are drawn in its tangent plane.
    """
    hold = {"type": "constant"}
    sections = config.references

    def build(
        section: Mapping[str, Any] | None, key: str, size: int, start: Any, **extra: Any
    ) -> Reference:
        return build_plugin(
            REFERENCES, section or hold, key, size=size, start=start, config_key=key, **extra
        )

    return ReferenceSet(
        build(sections.force, "references.force", 1, np.zeros(1)),
        build(sections.position, "references.position", m, x0, **position_context),
        build(sections.posture, "references.posture", n, q0),
    )


def _estimated_stiffness(config: ExperimentConfig, contact_model: ContactModel) -> float:
    estimates = config.estimates
    if estimates.stiffness is not None:
        return estimates.stiffness * estimates.stiffness_scale
    true_stiffness = getattr(contact_model, "stiffness", None)
    if true_stiffness is None:
        raise ConfigError(
            "estimates.stiffness",
            f"required: contact model '{contact_model.registered_name}' has no linear stiffness",
        )
    return float(true_stiffness) * estimates.stiffness_scale


def build_environment_estimate(
    config: ExperimentConfig,
    surface: Surface,
    stiffness: float,
    position_world: np.ndarray,
    controller_label: str | None = None,
) -> EnvironmentEstimate:
    """The controller's belief: fixed, or learnt online when ``estimates.online`` is set.

    The online estimator starts from the believed surface (its point closest to the start
    position ``position_world`` [m] and the normal there) and k̂ [N/m], and is updated once
    per control period (the period of the controller that runs).
    """
    if config.estimates.online is None:
        return EnvironmentEstimate(surface, stiffness)
    section = controller_section(config, controller_label)
    default_period = ControllerParams.model_fields["period"].default
    period = validate(
        ControllerParams, {"period": section.get("period", default_period)}, "controller"
    )
    normal = surface.normal_at(position_world)
    point = position_world - surface.signed_distance(position_world) * normal
    prior = EnvironmentPrior(stiffness, point, normal, period.period)
    estimator = build_plugin(ESTIMATORS, config.estimates.online, "estimates.online", prior=prior)
    return OnlineEnvironmentEstimate(surface, estimator)


def build_estimated_robot(
    config: ExperimentConfig, robot: RobotModel, base_dir: Path
) -> RobotModel:
    """The controller's model: an explicit URDF, or the plant's URDF with scale factors.

    Its joint friction and armature are its URDF's, changed by ``estimates.robot.friction``
    and ``estimates.robot.armature`` (never the plant's ``robot`` section).
    """
    estimate = config.estimates.robot
    model = _estimated_urdf_model(config, robot, base_dir)
    apply_joint_dynamics(
        model, **dict(estimate.friction), armature=estimate.armature, key="estimates.robot"
    )
    return model


def _estimated_urdf_model(
    config: ExperimentConfig, robot: RobotModel, base_dir: Path
) -> RobotModel:
    estimate = config.estimates.robot
    gravity = np.array(robot.model.gravity.linear)
    if estimate.urdf is not None:
        path = resolve_path(estimate.urdf, base_dir, "estimates.robot.urdf")
        model = RobotModel.from_urdf(path, robot.source.package_dirs, gravity=gravity)
        if model.nq != robot.nq:
            raise ConfigError(
                "estimates.robot.urdf",
                f"'{estimate.urdf}' has {model.nq} joints ({', '.join(model.joint_names)}), "
                f"the plant's robot has {robot.nq} ({', '.join(robot.joint_names)}): they must "
                "be equal",
            )
        return model
    if estimate.link_length_scale == 1.0 and estimate.mass_scale == 1.0:
        return RobotModel.from_urdf_string(robot.urdf_xml, robot.source, gravity=gravity)
    return estimated_robot(robot, estimate.link_length_scale, estimate.mass_scale)


def check_within_limits(q: np.ndarray, robot: RobotModel, key: str) -> None:
    """Raise a :class:`ConfigError` naming ``key`` if ``q`` [rad or m] is outside the URDF limits.

    Joints without limits (lower ≥ upper, or infinite bounds: continuous joints) are not
    checked.
    """
    lower, upper = robot.lower_position_limit, robot.upper_position_limit
    tolerance = 1e-9
    for name, value, low, high in zip(robot.joint_names, q, lower, upper, strict=True):
        if low < high and not low - tolerance <= value <= high + tolerance:
            raise ConfigError(
                key,
                f"joint '{name}' at {value:g} is outside its URDF limits [{low:g}, {high:g}]",
            )


def check_force_reference(config: ExperimentConfig, references: ReferenceSet, unilateral: bool):
    """A unilateral contact only pushes: a negative desired force is an input error.

    The force reference is sampled at 1001 instants over the run.
    """
    if not unilateral:
        return
    duration = config.simulation.duration
    for t in np.linspace(0.0, duration, 1001):
        value = float(references.force.sample(float(t)).value[0])
        if value < 0:
            raise ConfigError(
                "references.force",
                f"desires {value:g} N at t = {t:g} s; the contact is unilateral (the surface "
                "only pushes, the tool cannot pull): give a force ≥ 0",
            )


def joint_vector(value: Any, robot: RobotModel, key: str, name: str) -> np.ndarray:
    """One value per joint of ``robot`` (a scalar is broadcast); a wrong length names the joints."""
    try:
        return as_vector(value, robot.nq, key, name)
    except ConfigError as error:
        if "needed" not in error.message:
            raise
        joints = ", ".join(robot.joint_names)
        raise ConfigError(key, f"{error.message}; the joints, in order: {joints}") from None


def initial_state(
    config: ExperimentConfig, robot: RobotModel, task: TaskSpace
) -> tuple[np.ndarray, np.ndarray]:
    """q0 (optionally moved by IK onto ``initial.task_position``) and q̇0."""
    n = robot.nq
    q0 = joint_vector(config.initial.q, robot, "initial.q", "q")
    check_within_limits(q0, robot, "initial.q")
    v0 = (
        np.zeros(n)
        if config.initial.v is None
        else joint_vector(config.initial.v, robot, "initial.v", "v")
    )
    if config.initial.task_position is not None:
        target = as_vector(
            config.initial.task_position, task.m, "initial.task_position", "task_position"
        )
        q0 = solve_position_ik(robot, task, target, q0)
        try:
            check_within_limits(q0, robot, "initial.task_position")
        except ConfigError as error:
            where = error.message.replace("is outside", "outside")
            raise ConfigError(
                error.key,
                f"IK from initial.q reaches the target with {where}: give initial.q nearer a "
                "posture that reaches it within the limits",
            ) from None
    return q0, v0


def build_experiment(
    config: ExperimentConfig, base_dir: Path, controller_label: str | None = None
) -> Experiment:
    """Build robot, environment, estimates, references, controller and simulator.

    Parameters
    ----------
    config : validated experiment config.
    base_dir : directory that relative paths in the config are resolved against.
    controller_label : label of the controller to build (see :func:`controller_section`);
        default ``controller.type``.
    """
    robot = load_robot(config.robot, base_dir)
    # Orientation task coordinates are measured from the frame's orientation at initial.q.
    q_seed = joint_vector(config.initial.q, robot, "initial.q", "q")
    try:
        task = TaskSpace.at_configuration(
            robot, config.robot.frame_name, config.robot.task_axes, q_seed, config.robot.frame_type
        )
    except (FrameNotFound, AmbiguousFrame) as error:
        raise ConfigError("robot.frame", str(error)) from None
    surface: Surface = build_plugin(SURFACES, config.environment.surface, "environment.surface")
    contact_model = build_contact_model(config.environment.contact, "environment.contact", surface)
    model_estimate = build_estimated_robot(config, robot, base_dir)
    task_estimate = TaskSpace.at_configuration(
        model_estimate, config.robot.frame_name, config.robot.task_axes, q_seed,
        config.robot.frame_type,
    )  # fmt: skip
    surface_section = config.estimates.surface or config.environment.surface
    surface_estimate: Surface = build_plugin(SURFACES, surface_section, "estimates.surface")
    q0, v0 = initial_state(config, robot, task)
    state0 = RobotState(robot, task, q0, v0)
    environment = build_environment_estimate(
        config, surface_estimate, _estimated_stiffness(config, contact_model),
        state0.position_world, controller_label,
    )  # fmt: skip
    try:
        environment.force_directions(state0.position_world, task_estimate)
    except DimensionError as error:
        raise ConfigError("estimates.surface", str(error)) from None
    position_context = {
        "task": task, "surface": surface_estimate, "position_world": state0.position_world
    }  # fmt: skip
    references = build_references(config, state0.x, q0, task.m, robot.nq, **position_context)
    references = switch_references(references, config.events, **position_context)
    check_force_reference(config, references, getattr(contact_model, "unilateral", True))
    controller, section = build_controller(
        config, model_estimate, task_estimate, environment, references, controller_label, q0
    )
    check_controller_entries(config)
    plant_class = PLANTS.get(config.simulation.plant, "simulation.plant")
    plant = plant_class.from_options(robot, task.frame_id, contact_model, config.simulation)
    simulator = Simulator(
        plant,
        controller,
        references,
        task,
        config.simulation,
        force_noise_std=config.sensing.force_noise_std,
        seed=config.seed,
        events=build_event_schedule(
            config.events, config.simulation.duration, config.environment.contact,
            config.environment.surface, robot, config.robot.frame_name, config.seed,
        ),
    )  # fmt: skip
    return Experiment(
        config, robot, task, contact_model, model_estimate, task_estimate, environment,
        references, controller, plant, simulator, q0, v0,
        controller_label or str(config.controller["type"]), section,
    )  # fmt: skip
