"""Build the objects of one experiment from its validated config.

An experiment composes the controller of its config (built by
:func:`~afsmc_pin.experiments.runs.controller_build.build_controller_setup`, the path a real
robot's controller takes) with the plant, the true environment and the simulator. The
controller's beliefs ``estimates.stiffness`` and ``estimates.surface`` default to the true
environment's here, and only here.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from afsmc_pin.compiled import compile_seconds
from afsmc_pin.contacts.contact_model import ContactModel
from afsmc_pin.contacts.friction import build_contact_model
from afsmc_pin.controllers.controller import Controller
from afsmc_pin.controllers.estimation.environment_estimate import EnvironmentEstimate
from afsmc_pin.exceptions import AmbiguousFrame, ConfigError, FrameNotFound
from afsmc_pin.experiments.config import ExperimentConfig
from afsmc_pin.experiments.runs.controller_build import (
    build_controller,
    build_controller_setup,
    build_environment_estimate,
    build_estimated_robot,
    build_references,
    check_controller_entries,
    check_within_limits,
    controller_section,
    initial_state,
    joint_vector,
    load_robot,
)
from afsmc_pin.geometry.surface import SURFACES, Surface
from afsmc_pin.references.reference_set import ReferenceSet
from afsmc_pin.registry import build_plugin
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.simulation import (  # noqa: F401 (the modules register the built-in plants)
    mujoco_plant,
    pinocchio_plant,
)
from afsmc_pin.simulation.event_schedule import build_event_schedule
from afsmc_pin.simulation.plant import PLANTS, Plant
from afsmc_pin.simulation.reference_change import switch_references
from afsmc_pin.simulation.simulator import Simulator

__all__ = [
    "Experiment",
    "build_controller",
    "build_environment_estimate",
    "build_estimated_robot",
    "build_experiment",
    "build_references",
    "check_controller_entries",
    "check_force_reference",
    "check_within_limits",
    "controller_section",
    "initial_state",
    "joint_vector",
    "load_robot",
]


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
    build_compile_time : wall time numba spent compiling kernels while the experiment was
        built [s] (the plant's and the controller's, loaded or compiled at construction;
        0 once the machine's kernel cache holds them): before the simulation's clock.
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
    build_compile_time: float = 0.0


def believed_environment(config: ExperimentConfig, contact_model: ContactModel) -> ExperimentConfig:
    """``config`` with the beliefs it leaves out taken from its true environment.

    ``estimates.surface`` defaults to ``environment.surface``, ``estimates.stiffness`` to
    the true contact's linear stiffness (``estimates.stiffness_scale`` applies to either).
    """
    estimates = config.estimates
    update: dict[str, Any] = {}
    if estimates.surface is None:
        update["surface"] = config.environment.surface
    if estimates.stiffness is None:
        true_stiffness = getattr(contact_model, "stiffness", None)
        if true_stiffness is None:
            raise ConfigError(
                "estimates.stiffness",
                f"required: contact model '{contact_model.registered_name}' has no linear "
                "stiffness",
            )
        update["stiffness"] = float(true_stiffness)
    return config.model_copy(update={"estimates": estimates.model_copy(update=update)})


def check_force_reference(config: ExperimentConfig, references: ReferenceSet, unilateral: bool):
    """A unilateral contact only pushes: a negative desired force is an input error.

    The force reference is sampled at 1001 instants over the run; the error names the most
    negative (a ramp to −5 N is −5 N at its end, not the −1e-4 N of its first step).
    """
    if not unilateral:
        return
    times = np.linspace(0.0, config.simulation.duration, 1001)
    values = [float(references.force.sample(float(t)).value[0]) for t in times]
    lowest = int(np.argmin(values))
    if values[lowest] < 0:
        first = next(i for i, value in enumerate(values) if value < 0)
        raise ConfigError(
            "references.force",
            f"desires {values[lowest]:g} N at t = {times[lowest]:g} s (below 0 from t = "
            f"{times[first]:g} s); the contact is unilateral (the surface only pushes, the "
            "tool cannot pull): give a force ≥ 0",
        )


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
    compiled_before = compile_seconds()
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
    q0, v0 = initial_state(config, robot, task)

    def adapt_references(references: ReferenceSet, **position_context: Any) -> ReferenceSet:
        switched = switch_references(references, config.events, **position_context)
        check_force_reference(config, switched, getattr(contact_model, "unilateral", True))
        return switched

    setup = build_controller_setup(
        believed_environment(config, contact_model), base_dir, q0, robot=robot,
        controller_label=controller_label, adapt_references=adapt_references,
    )  # fmt: skip
    controller, references = setup.controller, setup.references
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
        config, robot, task, contact_model, setup.model, setup.task, setup.environment,
        references, controller, plant, simulator, q0, v0, setup.label, setup.section,
        compile_seconds() - compiled_before,
    )  # fmt: skip
