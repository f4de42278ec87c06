"""Online environment estimators: plugins that learn k, the surface point and normal."""

from __future__ import annotations

from abc import abstractmethod
from typing import Any, NamedTuple

import numpy as np

from afsmc_pin.registry import Plugin, Registry


class EnvironmentPrior(NamedTuple):
    """What the controller believes before it touches anything.

    Attributes
    ----------
    stiffness : k̂ [N/m].
    surface_point : a point of the believed surface, world [m], shape (3,).
    normal : believed outward unit normal there, world, shape (3,).
    period : control period: the estimator is updated once per period [s].
    """

    stiffness: float
    surface_point: np.ndarray
    normal: np.ndarray
    period: float


class OnlineEstimator(Plugin):
    """Learns the environment from measurements only, once per control step.

    The state is :attr:`stiffness` k̂ [N/m], :attr:`surface_point` [m] and :attr:`normal`
    (outward, unit), world frame; they start at the prior. :attr:`changes` counts the
    changes of the environment the estimator has detected (a new material, a moved
    surface) and :attr:`change_force_step` is the force step [N] the last one made (the
    measured force less what the fit before it predicted); a sliding-mode controller
    pre-loads its force integral at each one.

    Parameters
    ----------
    prior : the initial beliefs and the control period.
    """

    def __init__(self, prior: EnvironmentPrior) -> None:
        self.prior = prior
        self.reset()

    def reset(self) -> None:
        """Back to the prior."""
        self.stiffness = float(self.prior.stiffness)
        self.surface_point = np.array(self.prior.surface_point, dtype=float)
        self.normal = np.array(self.prior.normal, dtype=float)
        #: changes of the environment detected so far
        self.changes = 0
        #: the force step the last change made at the penetration of its detection [N]
        self.change_force_step = 0.0

    @classmethod
    def from_params(cls, params: Any, **context: Any) -> OnlineEstimator:
        """Build from validated parameters and ``context['prior']``."""
        return cls(context["prior"], params)  # type: ignore[call-arg]

    @property
    def estimates_normal(self) -> bool:
        """Whether :attr:`normal` is learnt (else the believed surface's normal is used)."""
        return False

    @abstractmethod
    def update(
        self, position_world: np.ndarray, velocity_world: np.ndarray, wrench_world: np.ndarray
    ) -> None:
        """Feed one measurement.

        Parameters
        ----------
        position_world : task frame position from the controller's FK [m], shape (3,).
        velocity_world : its linear velocity [m/s], shape (3,).
        wrench_world : measured force on the environment, world [N], shape (3,).
        """


ESTIMATORS: Registry[type[OnlineEstimator]] = Registry("online estimator", OnlineEstimator)
