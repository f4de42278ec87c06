"""A belief about the environment that an online estimator updates every control step."""

from __future__ import annotations

import numpy as np

from afsmc_pin.controllers.environment_estimate import EnvironmentEstimate
from afsmc_pin.controllers.online_estimator import OnlineEstimator
from afsmc_pin.geometry.surface import Surface


class OnlineEnvironmentEstimate(EnvironmentEstimate):
    """k̂, the surface point and n̂ read from an :class:`OnlineEstimator` at every step.

    Every controller that measures through
    :meth:`~afsmc_pin.controllers.feedback.Feedback.measure` gets K̂ = k̂ d̂ᵀ (so K⁺, K⁻ of
    eq. 6 and Ḟ = K̂ẋ of ``sensing.force_rate: model``) and the force direction d̂ = −n̂
    from the current estimate.

    Parameters
    ----------
    surface : the believed surface (the prior; its normal is used while ``normal``
        estimation is off).
    estimator : the online estimator (its state starts at the prior).
    """

    def __init__(self, surface: Surface, estimator: OnlineEstimator) -> None:
        super().__init__(surface, estimator.stiffness)
        self.estimator = estimator

    def observe(
        self, position_world: np.ndarray, velocity_world: np.ndarray, wrench_world: np.ndarray
    ) -> None:
        """Update the estimator with one measurement and read k̂ from it."""
        self.estimator.update(position_world, velocity_world, wrench_world)
        self.stiffness = self.estimator.stiffness

    @property
    def changes(self) -> int:
        """Changes of the environment the estimator has detected so far."""
        return self.estimator.changes

    @property
    def change_force_step(self) -> float:
        """The force step the estimator's last detected change made [N]."""
        return self.estimator.change_force_step

    def inward_direction(self, position_world: np.ndarray) -> np.ndarray:
        """d̂ = −n̂ of the estimate (or of the believed surface without normal estimation)."""
        if self.estimator.estimates_normal:
            return -self.estimator.normal
        return super().inward_direction(position_world)

    def log_fields(self) -> dict[str, np.ndarray | float]:
        """``est_stiffness`` [N/m], ``est_surface_point`` [m], ``est_normal`` (world)."""
        return {
            "est_stiffness": self.estimator.stiffness,
            "est_surface_point": self.estimator.surface_point.copy(),
            "est_normal": self.estimator.normal.copy(),
        }
