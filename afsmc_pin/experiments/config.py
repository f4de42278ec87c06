"""Experiment configuration: a strict schema for the YAML files, with dotted overrides."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Literal

import pydantic
import yaml

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.safe_yaml import YamlLimitError, load_yaml_text, read_yaml
from afsmc_pin.sensing_options import SensingOptions
from afsmc_pin.shipped import DEFAULT_CONFIG, find_config
from afsmc_pin.simulation.options import SimulationOptions
from afsmc_pin.validation import StrictModel, validate

#: The repository root in a source checkout (``tests/``, ``examples/``); the shipped configs
#: and URDFs are package data (:mod:`afsmc_pin.shipped`), not read from here.
PROJECT_ROOT = Path(__file__).resolve().parents[2]


PluginSection = dict[str, Any]


class FrameSelection(StrictModel):
    """A task frame chosen by name and type, where several frames share the name."""

    name: str
    type: Literal["body", "joint", "fixed_joint", "op_frame", "sensor"]


def check_output_name(value: str) -> str:
    """A results directory name: one path component, not empty, not ``.`` or ``..``.

    ``runs/<name>`` must stay inside ``runs/``: a name with a separator, an absolute name or
    a NUL byte would write elsewhere (or not at all).
    """
    if value in ("", ".", "..") or any(char in value for char in "/\\\0"):
        raise ValueError(
            f"{value!r} cannot name a results directory under runs/: give one path component "
            "(no '/', backslash or NUL; not '', '.' or '..')"
        )
    return value


class TaskCriteria(StrictModel):
    """When a run's task counts as met (the verdict ``task: met | missed``).

    Judged on the window of the last ``window`` seconds of the run [s] (the whole run if it
    is shorter), with the TRUE contact force (not the measured one) and the true task
    position: the run completed, max |F − F_d| ≤ ``force_tolerance`` [N] (default: 5 % of
    |F_d| at the end of the run, at least 0.5 N), and the largest tangential position error
    ≤ ``position_tolerance`` [m] (position task axes only; orientation axes are not judged),
    measured in the tangent plane at each instant's contact point; when the position
    reference's tool follows the surface normal (``orientation: normal``), the tool's tilt to
    the true inward normal within ``tilt_tolerance`` [deg] of the tilt asked for.
    """

    window: float = pydantic.Field(1.0, gt=0, description="[s]")
    force_tolerance: float | None = pydantic.Field(None, gt=0, description="[N]")
    position_tolerance: float = pydantic.Field(0.01, gt=0, description="[m]")
    tilt_tolerance: float = pydantic.Field(1.0, gt=0, description="[deg]")


#: A per-joint config value: one number for every joint, a list of one per joint (in the
#: robot's joint order), or a mapping joint name → value (the other joints keep the URDF's).
JointValues = float | list[float] | dict[str, float]


class JointFrictionConfig(StrictModel):
    """Joint friction (``robot.friction``, ``estimates.robot.friction``), per joint.

    ``coulomb`` F_c [N·m] (sliding friction), ``static`` F_s ≥ F_c [N·m] (breakaway torque,
    stiction; default: the Coulomb value) and ``viscous`` b [N·m·s/rad]. Each is a
    :data:`JointValues`; left out, the URDF's ``<dynamics friction damping>`` (friction →
    F_c = F_s, damping → b; 0 where the URDF gives none). Prismatic joints: N and N·s/m.
    """

    coulomb: JointValues | None = None
    static: JointValues | None = None
    viscous: JointValues | None = None


class RobotConfig(StrictModel):
    """The true robot: exactly one of ``urdf`` (a path) or ``example_robot_data`` (a name).

    ``locked_joints`` become fixed joints (e.g. a gripper's fingers): a list of names locked
    at 0, or a mapping name → position [rad or m]. ``frame`` is a frame name, or
    ``{name, type}`` where a link and a joint share the name (a bare name means the link's
    body frame then). ``inertial_check`` says what happens to inertial parameters no rigid
    body has (``afsmc_pin.robot.inertial_check``): ``warn`` (default: simulated as given,
    one warning listing each problem and its fix), ``strict`` (refused) or ``repair`` (the
    smallest fix, said). What cannot be simulated (NaN, negative mass, M(q) not positive
    definite) is refused in every mode.
    ``friction`` (:class:`JointFrictionConfig`) and ``armature`` [kg·m²]
    (rotor inertia reflected to the joint, added to M's diagonal; a :data:`JointValues`,
    default 0) are the plant's joints; the controller's model does not see them (it has
    ``estimates.robot.friction`` and ``estimates.robot.armature``).
    """

    urdf: str | None = None
    example_robot_data: str | None = None
    package_dirs: list[str] = []
    locked_joints: list[str] | dict[str, float] = []
    frame: str | FrameSelection
    task_axes: list[str]
    gravity: tuple[float, float, float] | None = None
    inertial_check: Literal["strict", "warn", "repair"] = "warn"
    friction: JointFrictionConfig = JointFrictionConfig()
    armature: JointValues | None = None

    @property
    def frame_name(self) -> str:
        """Name of the task frame."""
        return self.frame if isinstance(self.frame, str) else self.frame.name

    @property
    def frame_type(self) -> str | None:
        """Type of the task frame, if the config chose one."""
        return None if isinstance(self.frame, str) else self.frame.type

    @pydantic.model_validator(mode="after")
    def _one_source(self) -> RobotConfig:
        if (self.urdf is None) == (self.example_robot_data is None):
            raise ValueError("give exactly one of 'urdf' (a file) or 'example_robot_data' (a name)")
        return self


class InitialConfig(StrictModel):
    """Initial state: ``q`` (seed) and optionally a task position reached from it by IK."""

    q: list[float]
    v: list[float] | None = None
    task_position: list[float] | None = None


class EnvironmentConfig(StrictModel):
    """The true environment: surface geometry and contact model plugin sections."""

    surface: PluginSection
    contact: PluginSection


class RobotEstimateConfig(StrictModel):
    """The controller's robot model: an explicit URDF, or the plant's with scale factors.

    ``friction`` and ``armature`` are what the controller believes of its joints (as
    ``robot.friction`` and ``robot.armature``); left out, its URDF's ``<dynamics>`` and no
    armature, whatever the plant's ``robot`` section sets. Armature adds to the model's M
    (gains from the model, ẑ, the dynamic null space); friction is used only by a
    controller's ``friction_compensation``.
    """

    urdf: str | None = None
    link_length_scale: float | dict[str, float] = 1.0
    mass_scale: float | dict[str, float] = 1.0
    friction: JointFrictionConfig = JointFrictionConfig()
    armature: JointValues | None = None


class EstimatesConfig(StrictModel):
    """What the controller believes.

    ``stiffness`` [N/m] defaults to the true stiffness times ``stiffness_scale``; ``surface``
    defaults to the true surface. ``online`` (off by default) names an online estimator
    (``{type: rls, ...}``, see ``afsmc_pin.controllers.rls_environment``) that starts from
    these beliefs and learns k̂, the surface point and normal from the measurements.
    """

    robot: RobotEstimateConfig = RobotEstimateConfig()
    stiffness: float | None = pydantic.Field(None, gt=0)
    stiffness_scale: float = pydantic.Field(1.0, gt=0)
    surface: PluginSection | None = None
    online: PluginSection | None = None


class ReferencesConfig(StrictModel):
    """Desired force (l = 1), task position (m) and posture (n) reference sections.

    ``position`` and ``posture`` default to holding the initial value.
    """

    force: PluginSection
    position: PluginSection | None = None
    posture: PluginSection | None = None


class ControllerConfig(StrictModel):
    """A controller on its own, as it goes to a real robot (``afsmc_pin.load_controller``).

    ``robot`` (the URDF the controller's model comes from, with ``estimates.robot``),
    ``initial`` (the start pose: gains left out are derived there, the references start
    there), ``estimates`` (the controller's beliefs: ``stiffness`` and ``surface`` are
    required here, there is no environment to default them from), ``controller`` /
    ``controllers`` (as in an experiment), ``references`` and ``sensing``.
    """

    name: str = "experiment"
    description: str = ""
    robot: RobotConfig
    initial: InitialConfig
    estimates: EstimatesConfig = EstimatesConfig()
    controller: PluginSection
    controllers: dict[str, PluginSection] = {}
    references: ReferencesConfig
    sensing: SensingOptions = SensingOptions()

    @pydantic.field_validator("name")
    @classmethod
    def _safe_name(cls, value: str) -> str:
        return check_output_name(value)


class ExperimentConfig(ControllerConfig):
    """A whole experiment: a controller (:class:`ControllerConfig`) and its bench.

    ``controller.type`` names the controller that runs (a registered name or a label of
    ``controllers``); ``controllers`` (optional) maps a label to a controller section
    (``type`` defaults to the label). The section that runs is ``controllers.<label>``
    updated by the other keys of ``controller`` (``experiments.runs.build.controller_section``);
    ``afsmc-pin compare`` runs several labels on the same bench. ``environment`` is the
    truth the simulator uses (the controller's beliefs ``estimates.stiffness`` and
    ``estimates.surface`` default to it). ``events`` lists
    scheduled changes of the true environment, the force sensor and the plant
    (``{type: kind, at: t, duration: Δt, ...}``, see ``afsmc_pin.simulation.event``).
    """

    seed: int = pydantic.Field(0, ge=0, lt=2**63, description="seed of the sensor noise")
    environment: EnvironmentConfig
    simulation: SimulationOptions = SimulationOptions()
    events: list[PluginSection] = []
    task: TaskCriteria = TaskCriteria()


def apply_overrides(data: dict[str, Any], overrides: Sequence[str]) -> dict[str, Any]:
    """Apply ``dotted.key=value`` overrides (values parsed as YAML) to a nested mapping."""
    for override in overrides:
        set_dotted(data, *parse_override(override))
    return data


def parse_override(override: str) -> tuple[str, Any]:
    """Split one ``dotted.key=value`` string into the key and its value (parsed as YAML)."""
    key, sep, text = override.partition("=")
    if not sep or not key:
        raise ConfigError("--set", f"'{override}' is not of the form dotted.key=value")
    try:
        return key, load_yaml_text(text)
    except YamlLimitError as error:
        raise ConfigError(key, f"value refused: {error}") from None
    except yaml.YAMLError:
        raise ConfigError(key, f"value '{text}' is not valid YAML") from None


def set_dotted(data: dict[str, Any], key: str, value: Any) -> None:
    """Set ``data[a][b][c] = value`` for ``key = 'a.b.c'``, creating mappings on the way."""
    node = data
    parts = key.split(".")
    for depth, part in enumerate(parts[:-1]):
        child = node.get(part)
        if child is None:
            child = node[part] = {}
        if not isinstance(child, dict):
            raise ConfigError(
                ".".join(parts[: depth + 1]), f"is {child!r}, not a mapping: cannot set '{key}'"
            )
        node = child
    node[parts[-1]] = value


def load_config(
    path: str | Path | None = None, overrides: Sequence[str] = ()
) -> tuple[ExperimentConfig, Path]:
    """Load and validate an experiment file.

    Returns the config and the directory that relative paths in it are resolved against (the
    file's directory).

    Parameters
    ----------
    path : YAML file, or a shipped config's name (``arms/ur5_wall``); None for the paper's
        nominal experiment.
    overrides : ``dotted.key=value`` strings applied before validation.
    """
    path = find_config(path) if path is not None else DEFAULT_CONFIG
    data = apply_overrides(read_yaml(path), overrides)
    return parse_config(data), path.resolve().parent


def parse_config(data: Mapping[str, Any]) -> ExperimentConfig:
    """Validate a config mapping."""
    return validate(ExperimentConfig, data)


def parse_controller_config(data: Mapping[str, Any]) -> ControllerConfig:
    """Validate a controller config; one with an ``environment`` is a whole experiment.

    An experiment file is validated whole (its simulation sections too: nothing in it goes
    unchecked); the controller is then built from its controller sections alone.
    """
    if "environment" in data:
        return validate(ExperimentConfig, data)
    return validate(ControllerConfig, data)


def resolve_path(value: str, base_dir: Path, key: str) -> Path:
    """A file path from the config: absolute, or relative to the config file's directory."""
    path = Path(value).expanduser()
    candidate = path if path.is_absolute() else base_dir / path
    if not candidate.exists():
        raise ConfigError(key, f"file '{value}' does not exist (looked for '{candidate}')")
    return candidate.resolve()


def dump_config(config: ExperimentConfig) -> str:
    """The config as YAML (plugin sections included, aliases such as ``lambda`` kept)."""
    return yaml.safe_dump(config.model_dump(mode="json", by_alias=True), sort_keys=False)
