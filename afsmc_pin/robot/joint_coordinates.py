"""Joint angles ↔ Pinocchio's configuration vector.

Configs, controllers and logs speak joint angles q ∈ Rⁿ (one per joint, n = Pinocchio's nv),
the coordinates the joint velocities q̇ are the rates of. Pinocchio represents a continuous
(unbounded revolute) joint by the unit complex number (cos θ, sin θ), so its configuration
vector has nq = n + (number of continuous joints) entries. Angles integrate exactly as
θ ← θ + h θ̇ (the exponential map of the circle in its angle chart, what ``pin.integrate``
does), so the plant and every controller integrate and difference angles directly, and this
one place converts them whenever a configuration goes into Pinocchio.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from afsmc_pin.exceptions import RobotLoadError


@dataclass(frozen=True)
class JointCoordinates:
    """Where each joint's angle sits in the configuration vector.

    Attributes
    ----------
    nq : size of Pinocchio's configuration vector.
    nv : number of joint angles n.
    plain_q, plain_v : configuration and angle indices of one-coordinate joints.
    circle_q, circle_v : index of cos θ (sin θ follows) and angle index of continuous joints.
    """

    nq: int
    nv: int
    plain_q: np.ndarray
    plain_v: np.ndarray
    circle_q: np.ndarray
    circle_v: np.ndarray

    @classmethod
    def of_model(cls, model: pin.Model) -> JointCoordinates:
        """Index the joints of a fixed-base arm.

        Raises
        ------
        RobotLoadError
            If a joint is neither one-coordinate (revolute, prismatic) nor continuous
            (a free-flyer, planar or spherical joint).
        """
        plain_q, plain_v, circle_q, circle_v = [], [], [], []
        for index in range(1, model.njoints):
            joint = model.joints[index]
            if joint.nq == 1 and joint.nv == 1:
                plain_q.append(joint.idx_q)
                plain_v.append(joint.idx_v)
            elif joint.nq == 2 and joint.nv == 1:
                circle_q.append(joint.idx_q)
                circle_v.append(joint.idx_v)
            else:
                raise RobotLoadError(
                    f"joint '{model.names[index]}' of robot '{model.name}' is a "
                    f"{joint.shortname()} (nq = {joint.nq}, nv = {joint.nv}): only revolute, "
                    "continuous and prismatic joints are supported (a fixed-base arm)"
                )
        return cls(
            int(model.nq),
            int(model.nv),
            np.array(plain_q, dtype=int),
            np.array(plain_v, dtype=int),
            np.array(circle_q, dtype=int),
            np.array(circle_v, dtype=int),
        )

    @property
    def has_continuous(self) -> bool:
        """Whether any joint is continuous (then nq > nv)."""
        return self.circle_v.size > 0

    def configuration(self, q: np.ndarray) -> np.ndarray:
        """Configuration vector (size nq) of joint angles ``q`` (size nv); ``q`` if nq = nv."""
        if not self.has_continuous:
            return q
        configuration = np.empty(self.nq)
        configuration[self.plain_q] = q[self.plain_v]
        angle = q[self.circle_v]
        configuration[self.circle_q] = np.cos(angle)
        configuration[self.circle_q + 1] = np.sin(angle)
        return configuration

    def angles(self, configuration: np.ndarray) -> np.ndarray:
        """Joint angles (size nv) of a configuration vector; θ = atan2(sin θ, cos θ)."""
        configuration = np.asarray(configuration, dtype=float)
        if not self.has_continuous:
            return configuration.copy()
        q = np.empty(self.nv)
        q[self.plain_v] = configuration[self.plain_q]
        q[self.circle_v] = np.arctan2(
            configuration[self.circle_q + 1], configuration[self.circle_q]
        )
        return q

    def limits(self, configuration_limit: np.ndarray, unbounded: float) -> np.ndarray:
        """Per-angle position limits from Pinocchio's per-coordinate ones, shape (nv,).

        A continuous joint has no position limit: ``unbounded`` (±∞).
        """
        configuration_limit = np.asarray(configuration_limit, dtype=float)
        limit = np.full(self.nv, float(unbounded))
        limit[self.plain_v] = configuration_limit[self.plain_q]
        return limit
