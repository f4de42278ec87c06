"""Build a controller from its config alone: robot, estimates, references, controller, sensing.

This is the controller as it goes to a real robot (:func:`load_controller`): no plant, no
simulator, no true environment. An experiment (:mod:`~afsmc_pin.experiments.runs.build`) builds
its controller through the same :func:`build_controller_setup` and composes it with a
plant, the true environment and the simulator.

The controller's start state, its references and its environment estimate's start point
come from the controller's own (estimated) model at the start pose q0.
"""

from __future__ import annotations

import copy
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from afsmc_pin.controllers.controller import (
    CONTROLLERS,
    Controller,
    ControllerContext,
    ControllerParams,
)
from afsmc_pin.controllers.estimation.environment_estimate import EnvironmentEstimate
from afsmc_pin.controllers.estimation.online_environment_estimate import OnlineEnvironmentEstimate
from afsmc_pin.controllers.estimation.online_estimator import ESTIMATORS, EnvironmentPrior
from afsmc_pin.exceptions import (
    AfsmcWarning,
    AmbiguousFrame,
    ConfigError,
    DimensionError,
    FrameNotFound,
)
from afsmc_pin.experiments.config import (
    ControllerConfig,
    RobotConfig,
    apply_overrides,
    parse_controller_config,
    resolve_path,
)
from afsmc_pin.experiments.safe_yaml import read_yaml
from afsmc_pin.geometry.surface import SURFACES, Surface
from afsmc_pin.references.reference import REFERENCES, Reference
from afsmc_pin.references.reference_set import ReferenceSet
from afsmc_pin.registry import build_plugin
from afsmc_pin.robot.estimated_model import estimated_robot
from afsmc_pin.robot.inertial_check import InertialWarning
from afsmc_pin.robot.inverse_kinematics import solve_position_ik
from afsmc_pin.robot.joint_friction import apply_joint_dynamics
from afsmc_pin.robot.locked_joints import locked_positions
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.robot_state import RobotState
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.validation import as_vector, validate


def load_robot(config: RobotConfig, base_dir: Path) -> RobotModel:
    """Load the true robot: a URDF path (relative to ``base_dir``) or an example-robot-data name.

    The joints of ``robot.locked_joints`` are made fixed; ``robot.friction`` and
    ``robot.armature`` change the URDF's joint dynamics.
    """
    gravity = None if config.gravity is None else np.array(config.gravity)
    locked = locked_positions(config.locked_joints)
    check = config.inertial_check
    if config.example_robot_data is not None:
        robot = RobotModel.from_example_robot_data(
            config.example_robot_data, gravity, locked, check
        )
    else:
        urdf = str(config.urdf)  # RobotConfig guarantees exactly one source
        path = resolve_path(urdf, base_dir, "robot.urdf")
        package_dirs = tuple(
            resolve_path(directory, base_dir, "robot.package_dirs")
            for directory in config.package_dirs
        )
        robot = RobotModel.from_urdf(path, package_dirs or (path.parent,), gravity, locked, check)
    apply_joint_dynamics(robot, **dict(config.friction), armature=config.armature, key="robot")
    return robot


def controller_section(config: ControllerConfig, label: str | None = None) -> dict[str, Any]:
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


def check_controller_entries(config: ControllerConfig) -> None:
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
    config: ControllerConfig,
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
    config: ControllerConfig,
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


def build_environment_estimate(
    config: ControllerConfig,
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
    config: ControllerConfig, robot: RobotModel, base_dir: Path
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
    config: ControllerConfig, robot: RobotModel, base_dir: Path
) -> RobotModel:
    estimate = config.estimates.robot
    gravity = np.array(robot.model.gravity.linear)
    if estimate.urdf is not None:
        path = resolve_path(estimate.urdf, base_dir, "estimates.robot.urdf")
        model = RobotModel.from_urdf(
            path, robot.source.package_dirs, gravity=gravity, inertial_check=robot.inertial_check
        )
        if model.nq != robot.nq:
            raise ConfigError(
                "estimates.robot.urdf",
                f"'{estimate.urdf}' has {model.nq} joints ({', '.join(model.joint_names)}), "
                f"the plant's robot has {robot.nq} ({', '.join(robot.joint_names)}): they must "
                "be equal",
            )
        return model
    if estimate.link_length_scale == 1.0 and estimate.mass_scale == 1.0:
        with warnings.catch_warnings():  # the plant's URDF: its problems were reported
            warnings.simplefilter("ignore", InertialWarning)
            return RobotModel.from_urdf_string(robot.urdf_xml, robot.source, gravity)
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
    config: ControllerConfig, robot: RobotModel, task: TaskSpace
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


@dataclass(frozen=True)
class JointInterface:
    """What a driver must match: the joints in the order of q, q̇ and τ, and their limits.

    Attributes
    ----------
    names : the moving joints, in order.
    locked : joints of the URDF made fixed (``robot.locked_joints``), name → position
        [rad or m]: the real ones must be held there.
    lower, upper : position limits [rad or m], (n,) each (±inf where the URDF gives none).
    velocity : velocity limits [rad/s or m/s], (n,).
    effort : effort limits [N·m or N], (n,): clip τ there (the controller does not); inf
        where the URDF gives none (``effort="0"``, as ROS-Industrial's URDFs do): clip at
        the drive's own limits (:func:`load_controller` warns).
    """

    names: tuple[str, ...]
    locked: Mapping[str, float]
    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray


@dataclass(frozen=True)
class ControllerSetup:
    """A built controller and what a driver needs to run it.

    Attributes
    ----------
    controller : call ``controller.compute_torque(t, q, v, measured_wrench)`` once per
        ``period``.
    joints : joint order, locked joints and limits.
    period : the control period [s].
    task_frame : the URDF frame the task is at (the tool's contact point).
    sensor_frame : the force/torque sensor's frame (``sensing.force_sensor.frame``), or
        None: ``measured_wrench`` is then the force on the environment, world axes.
    sensor_convention : ``on_robot`` / ``on_environment``, or None without a sensor.
    urdf : the URDF file the controller's model was read from (None for a model built in
        memory).
    q0 : the start pose the gains were derived at and the references start from [rad].
    model, task : the controller's estimated robot model and its task space.
    environment : the controller's estimated surface and stiffness.
    references : F_d, x_d, q_d.
    label : the controller's label; section : its section as run (defaults filled in).
    """

    controller: Controller
    joints: JointInterface
    period: float
    task_frame: str
    sensor_frame: str | None
    sensor_convention: str | None
    urdf: Path | None
    q0: np.ndarray
    model: RobotModel
    task: TaskSpace
    environment: EnvironmentEstimate
    references: ReferenceSet
    label: str
    section: Mapping[str, Any]


def _believed_stiffness(config: ControllerConfig) -> float:
    """k̂ [N/m]: ``estimates.stiffness`` times ``estimates.stiffness_scale``."""
    estimates = config.estimates
    if estimates.stiffness is None:
        raise ConfigError(
            "estimates.stiffness",
            "required: the stiffness k̂ [N/m] the controller believes (only an experiment "
            "defaults it to its true environment's)",
        )
    return estimates.stiffness * estimates.stiffness_scale


def _believed_surface(config: ControllerConfig) -> Surface:
    if config.estimates.surface is None:
        raise ConfigError(
            "estimates.surface",
            "required: the surface the controller believes, e.g. {type: plane, point: [x, y, "
            "z], normal: [nx, ny, nz]} (only an experiment defaults it to its true "
            "environment's)",
        )
    return build_plugin(SURFACES, config.estimates.surface, "estimates.surface")


def build_controller_setup(
    config: ControllerConfig,
    base_dir: Path,
    q0: np.ndarray | None = None,
    *,
    robot: RobotModel | None = None,
    controller_label: str | None = None,
    adapt_references: Callable[..., ReferenceSet] | None = None,
) -> ControllerSetup:
    """Build the controller of ``config`` from its controller sections alone.

    Parameters
    ----------
    config : a controller config (an experiment's is one, its beliefs filled in).
    base_dir : directory that relative paths in the config are resolved against.
    q0 : the start pose [rad], (n,): the robot's measured joints; default ``initial`` (with
        ``initial.task_position``, by IK on the controller's model).
    robot : ``robot`` already loaded (an experiment's plant robot), or None to load it.
    controller_label : the controller to build (:func:`controller_section`).
    adapt_references : called as ``adapt_references(references, task=, surface=,
        position_world=)`` to change the references (an experiment's scheduled changes).
    """
    robot = load_robot(config.robot, base_dir) if robot is None else robot
    model = build_estimated_robot(config, robot, base_dir)
    q_seed = joint_vector(config.initial.q, model, "initial.q", "q")
    try:
        task = TaskSpace.at_configuration(
            model, config.robot.frame_name, config.robot.task_axes, q_seed,
            config.robot.frame_type,
        )  # fmt: skip
    except (FrameNotFound, AmbiguousFrame) as error:
        raise ConfigError("robot.frame", str(error)) from None
    surface = _believed_surface(config)
    if q0 is None:
        q0 = initial_state(config, model, task)[0]
    else:
        q0 = joint_vector(q0, model, "q0", "q")
        check_within_limits(q0, model, "q0")
    state0 = RobotState(model, task, q0, np.zeros(model.nq))
    environment = build_environment_estimate(
        config, surface, _believed_stiffness(config), state0.position_world, controller_label
    )
    try:
        environment.force_directions(state0.position_world, task)
    except DimensionError as error:
        raise ConfigError("estimates.surface", str(error)) from None
    context = {"task": task, "surface": surface, "position_world": state0.position_world}
    references = build_references(config, state0.x, q0, task.m, model.nq, **context)
    if adapt_references is not None:
        references = adapt_references(references, **context)
    controller, section = build_controller(
        config, model, task, environment, references, controller_label, q0
    )
    check_controller_entries(config)
    sensor = config.sensing.force_sensor
    effort = model.effort_limit
    joints = JointInterface(
        tuple(model.joint_names), locked_positions(config.robot.locked_joints),
        model.lower_position_limit, model.upper_position_limit,
        np.array(model.model.velocityLimit, dtype=float), np.where(effort > 0, effort, np.inf),
    )  # fmt: skip
    return ControllerSetup(
        controller, joints, controller.period, config.robot.frame_name,
        None if sensor is None else sensor.frame, None if sensor is None else sensor.convention,
        robot.source.urdf_path, q0, model, task, environment, references,
        controller_label or str(config.controller["type"]), section,
    )  # fmt: skip


def load_controller(
    config: str | Path | Mapping[str, Any] | ControllerConfig,
    overrides: Sequence[str] = (),
    q0: Any = None,
    base_dir: str | Path | None = None,
    warm_up: bool = True,
) -> ControllerSetup:
    """A controller for a real robot, from a YAML file (or a mapping or a parsed config).

    Parameters
    ----------
    config : a controller config (:class:`~afsmc_pin.experiments.config.ControllerConfig`),
        or a whole experiment's (validated whole; its environment, simulation and events
        are not used, so its beliefs ``estimates.stiffness`` and ``estimates.surface``
        must be given).
    overrides : ``dotted.key=value`` strings applied before validation.
    q0 : the robot's measured joint angles at start [rad], (n,): gains are derived there,
        the references start there; default the config's ``initial``.
    base_dir : where relative paths resolve (default: the file's directory, or the current
        one).
    warm_up : load every kernel now (:meth:`Controller.warm_up`), so that the first call of
        the loop costs what the others do.

    The controller's calls are guarded as a driver's (:meth:`Controller.guard`): a t before
    the previous call's, a q more than
    :data:`~afsmc_pin.controllers.measurement.measurement_inputs.LIMIT_MARGIN` outside the
    URDF limits, and (without a force sensor) a force pulling out of the material are
    refused; ``setup.controller.guard(...)`` sets other margins.
    """
    if isinstance(config, ControllerConfig):
        if overrides:
            raise ConfigError(
                "overrides", "apply overrides to a file or a mapping, not to a parsed config"
            )
        parsed, directory = config, Path.cwd()
    elif isinstance(config, Mapping):
        parsed = parse_controller_config(apply_overrides(copy.deepcopy(dict(config)), overrides))
        directory = Path.cwd()
    else:
        path = Path(config)
        parsed = parse_controller_config(apply_overrides(read_yaml(path), overrides))
        directory = path.resolve().parent
    setup = build_controller_setup(
        parsed, Path(base_dir) if base_dir is not None else directory, q0
    )
    unlimited = [
        name for name, limit in zip(setup.joints.names, setup.joints.effort, strict=True)
        if limit == np.inf
    ]  # fmt: skip
    if unlimited:
        warnings.warn(
            f"effort limits are 0 (none given in the URDF) for {', '.join(unlimited)}: "
            "joints.effort is inf there; clip τ at the drives' own limits",
            AfsmcWarning,
            stacklevel=2,
        )
    setup.controller.guard()  # a driver's checks: joint limits, a pulling force
    if warm_up:
        setup.controller.warm_up(setup.q0)
    return setup
