"""The controller's belief about the environment: surface geometry and stiffness k̂."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from afsmc_pin.exceptions import DimensionError
from afsmc_pin.geometry.surface import Surface
from afsmc_pin.robot.task_space import TaskSpace


class ForceDirections(NamedTuple):
    """Force subspace at the current contact point.

    Attributes
    ----------
    direction_world : unit vector into the material (−n̂), world frame, shape (l, 3).
    K_hat : stiffness estimate K̂ = k̂ d̂ᵀ in task coordinates [N/m], shape (l, m) (eq. 4).
    """

    direction_world: np.ndarray
    K_hat: np.ndarray


class EnvironmentEstimate:
    """Estimated surface and stiffness; K̂ is built at the current contact point.

    These beliefs are fixed: :meth:`observe` leaves them as they are. An
    :class:`~afsmc_pin.controllers.online_environment_estimate.OnlineEnvironmentEstimate`
    learns them from the measurements instead.

    Parameters
    ----------
    surface : the controller's estimate of the surface (may differ from the true one).
    stiffness : k̂ [N/m].
    """

    def __init__(self, surface: Surface, stiffness: float) -> None:
        if not stiffness > 0:
            raise DimensionError(f"estimated stiffness must be > 0 [N/m], got {stiffness}")
        self.surface = surface
        self.stiffness = float(stiffness)
        #: K̂ and d̂ of a flat surface under beliefs that never change, made once
        self._constant_directions: ForceDirections | None = None

    def observe(
        self, position_world: np.ndarray, velocity_world: np.ndarray, wrench_world: np.ndarray
    ) -> None:
        """Take one measurement into account; fixed beliefs do not change.

        Called by :meth:`~afsmc_pin.controllers.feedback.Feedback.measure` once per control
        step, before :meth:`force_directions`.

        Parameters
        ----------
        position_world : task frame position the controller believes [m], shape (3,).
        velocity_world : its linear velocity [m/s], shape (3,).
        wrench_world : measured force on the environment, world [N], shape (3,).
        """

    @property
    def changes(self) -> int:
        """Changes of the environment detected so far (fixed beliefs: none)."""
        return 0

    @property
    def change_force_step(self) -> float:
        """The force step the last detected change made [N] (fixed beliefs: none)."""
        return 0.0

    def inward_direction(self, position_world: np.ndarray) -> np.ndarray:
        """Unit direction into the material d̂ = −n̂ at ``position_world``, world, (3,)."""
        return -self.surface.normal_at(position_world)

    def force_directions(self, position_world: np.ndarray, task: TaskSpace) -> ForceDirections:
        """K̂ = k̂ d̂ᵀ with d̂ = −n̂(position) expressed in the task coordinates, l = 1.

        Fixed beliefs (a class that does not override :meth:`observe`) about a surface with
        one normal everywhere (``surface.constant_normal``) give the same K̂ at every
        position: it is made once (do not write into it).
        """
        if self._constant_directions is not None:
            return self._constant_directions
        directions = self._directions_at(position_world, task)
        if type(self).observe is EnvironmentEstimate.observe and self.surface.constant_normal:
            self._constant_directions = directions
        return directions

    def _directions_at(self, position_world: np.ndarray, task: TaskSpace) -> ForceDirections:
        direction = self.inward_direction(position_world)
        direction_task = task.from_world(direction)
        if direction_task @ direction_task < 1e-12:  # |d̂ in task coordinates| < 1e-6
            raise DimensionError(
                f"the surface normal {(-direction).tolist()} has no component along the task "
                f"axes {list(task.axes)}: force cannot be controlled"
            )
        return ForceDirections(direction[None, :], self.stiffness * direction_task[None, :])

    def log_fields(self) -> dict[str, np.ndarray | float]:
        """Estimates to log each step (none: fixed beliefs are in the config)."""
        return {}
