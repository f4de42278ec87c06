"""Controller interface: measurements in, joint torques out, at the controller's own rate."""

from __future__ import annotations

from abc import abstractmethod
from dataclasses import dataclass
from typing import Any

import numpy as np
import pydantic

from afsmc_pin.compiled import numpy_view
from afsmc_pin.controllers.environment_estimate import EnvironmentEstimate
from afsmc_pin.controllers.sensing import SensingOptions, TaskMeasurement
from afsmc_pin.references.reference_set import ReferenceSet
from afsmc_pin.registry import Plugin, Registry
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.validation import StrictModel


@dataclass(frozen=True)
class ControllerContext:
    """Everything a controller may know: its own estimated models, never the plant's.

    Attributes
    ----------
    robot : the controller's estimated robot model.
    task : task frame and axes on the estimated model.
    environment : estimated surface and stiffness.
    references : desired force, position and posture trajectories.
    period : control period [s]; the torque is held between updates.
    sensing : how x and Ḟ are obtained.
    initial_q : the measured joint angles at start [rad], (n,): gains a config leaves out are
        derived from the estimated model there (:mod:`~afsmc_pin.controllers.model_gains`).
    """

    robot: RobotModel
    task: TaskSpace
    environment: EnvironmentEstimate
    references: ReferenceSet
    period: float
    sensing: SensingOptions
    initial_q: np.ndarray | None = None


class Controller(Plugin):
    """A hybrid force/position controller.

    ``compute_torque`` is called once per control period with what a real robot measures;
    the controller keeps its own state (integrals, adapted parameters) between calls, so the
    same object can run in a real 1 kHz loop.

    Parameters
    ----------
    context : estimated models, references, period and sensing options.
    """

    def __init__(self, context: ControllerContext) -> None:
        self.context = context
        self.robot = context.robot
        self.task = context.task
        self.period = float(context.period)

    @classmethod
    def from_params(cls, params: Any, **context: Any) -> Any:
        """Build from validated parameters and ``context['context']``.

        Every registered controller takes ``(context, params)``; one without parameters
        overrides this.
        """
        return cls(context["context"], params)  # type: ignore[call-arg]

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """``params`` with every gain left out (None) derived from the estimated model.

        Called by the constructors of controllers whose gains have model-derived defaults;
        a subclass fills its own fields after ``super().with_model_gains`` (see
        :mod:`~afsmc_pin.controllers.model_gains`). The default derives nothing.
        """
        return params

    @abstractmethod
    def compute_torque(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        measured_wrench: np.ndarray,
        measured_task: TaskMeasurement | None = None,
    ) -> np.ndarray:
        """Joint torques for one control period.

        Parameters
        ----------
        t : time [s].
        q : measured joint positions [rad], shape (n,).
        v : measured joint velocities [rad/s], shape (n,).
        measured_wrench : force the end effector exerts on the environment, world frame
            [N], shape (3,) (a wrist force sensor).
        measured_task : external measurement of the task frame, used when
            ``sensing.position == 'measured'``.

        Returns
        -------
        Joint torques τ [N·m], shape (n,).
        """

    @abstractmethod
    def reset(self) -> None:
        """Return to the initial internal state (integrals, adapted parameters)."""

    @abstractmethod
    def diagnostics(self) -> dict[str, np.ndarray]:
        """Internal signals of the last step (sliding variables, adapted parameters) to log.

        The arrays may be views of the controller's buffers, overwritten by the next
        :meth:`compute_torque`: copy what you keep.
        """

    def workspace_views(self, workspace: np.ndarray, **arrays: np.ndarray) -> dict[str, np.ndarray]:
        """``arrays`` as NumPy views of ``workspace`` (their ``base``), made once each.

        For :meth:`diagnostics` of a controller whose buffers are parts of one array: the
        same views at every call, and a reader can tell which buffer they belong to (an
        array not in ``workspace`` is given as it is).
        """
        cache = self.__dict__.setdefault("_workspace_views", {})
        out = {}
        for name, array in arrays.items():
            cached = cache.get(name)
            if cached is None or cached[0] is not array:
                view = array
                if np.shares_memory(array, workspace):
                    view = numpy_view(workspace, array)
                cached = cache[name] = (array, view)
            out[name] = cached[1]
        return out


class ControllerParams(StrictModel):
    """Parameters every controller has: the control period [s] and the task bandwidth.

    ``bandwidth`` ω_b [1/s] (default 10) is the one knob of the gains a config leaves out:
    force and position errors are meant to decay as e^(−ω_b t); every gain not given is
    derived from it and the estimated model (:mod:`~afsmc_pin.controllers.model_gains`).
    ``friction_compensation`` (off by default) adds the joint friction of the controller's
    model (``estimates.robot.friction``) to the torque, F̂_c tanh(w/v_s) + b̂ w, at the
    reference velocity q̇_r (sliding-mode family) or the measured q̇ (task-space laws);
    ``friction_velocity`` is the smooth zone v_s [rad/s] (task-space laws: at least
    2 F̂_c,j / d_j per joint, d_j the law's joint damping;
    :mod:`~afsmc_pin.controllers.friction_compensation`).
    """

    period: float = pydantic.Field(1e-3, gt=0, description="control period [s]")
    bandwidth: float = pydantic.Field(
        10.0, gt=0, description="task bandwidth ω_b of the derived gains [1/s]"
    )
    friction_compensation: bool = pydantic.Field(
        False, description="add the model's joint friction (estimates.robot.friction)"
    )
    friction_velocity: float = pydantic.Field(
        0.01, gt=0, description="smooth zone v_s of the friction compensation [rad/s]"
    )


CONTROLLERS: Registry[type[Controller]] = Registry("controller", Controller)
