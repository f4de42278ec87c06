"""Joint friction compensation from the controller's model (``controller.friction_compensation``).

The controller adds the friction its model states (``estimates.robot.friction``: F̂_c, b̂)
at a velocity w it chooses:

    τ ← τ + F̂_c tanh(w / v_s) + b̂ w,   per joint, v_s the smooth zone [rad/s].

**The sliding-mode family uses w = q̇_r**, the reference velocity of eq. (15), as Slotine and
Li do for their adaptive law. With s = q̇ − q̇_r the plant's friction f(q̇) = f(q̇_r + s) and
the compensation f̂(q̇_r) leave in M ṡ + C s = … the difference f(q̇_r + s) − f̂(q̇_r); for
f̂ = f and any friction law that is monotone in the velocity (Coulomb, viscous and their
smooth versions) sᵀ (f(q̇_r + s) − f(q̇_r)) ≥ 0, so the residual is dissipative in
L = ½ sᵀ M s: the derivative of eq. (24) keeps −sᵀ K_D s and gains a term ≤ 0. The
compensation needs no measured velocity near zero (q̇_r comes from the references and the
task errors, without the joint's noise or its stick), and it is a torque the law would
otherwise have to build up through its integrals while the joint sticks.

**The task-space laws (hybrid PID, impedance) have no joint reference velocity**: their law
is a task force through Jᵀ. They compensate at the joint velocity the references plan,
w = J⁺ẋ_d + (I − J⁺J) q̇_d, a function of time only (``planned_motion_into`` in
:mod:`~afsmc_pin.controllers.task_space.task_space_controller`). At the measured q̇ the
friction the law met, f(q̇) − F̂_c tanh(q̇/v_s), was F_s at rest and F_c − F̂_c ≈ 0 once
sliding: an effective stiction of F̂_c, on which the law's integrals (∫F̃, ∫S_x x̃)
hunt, breaking a joint away and overshooting past the set-point (TALOS pressing 10 N:
5.1 to 15.2 N at 0.26 Hz for 120 s). At the planned w the residual f(q̇) − f̂(w(t)) is
the plant's own monotone friction shifted by a known time-varying torque: no friction
level drops when a joint starts to slide, and with the references at rest w = 0 and the
stuck arm holds (docs/theory/joint_friction.md).

The static (breakaway) level is not compensated: F̂_s > F̂_c matters only at rest, where
a compensation has no velocity to take the direction from.
"""

from __future__ import annotations

import math

import numpy as np

from afsmc_pin.compiled import kernel
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.robot.robot_model import RobotModel


@kernel
def add_friction_compensation(coulomb, viscous, smoothing, velocity, tau):
    """τ_j += F̂_c,j tanh(w_j / v_s,j) + b̂_j w_j (module docstring), in place.

    Parameters
    ----------
    coulomb, viscous : F̂_c [N·m], b̂ [N·m·s/rad], (n,).
    smoothing : v_s [rad/s], (n,), > 0.
    velocity : w [rad/s], (n,).
    tau : τ [N·m], (n,), changed in place.
    """
    for j in range(tau.size):
        w = velocity[j]
        tau[j] += coulomb[j] * math.tanh(w / smoothing[j]) + viscous[j] * w


@kernel
def add_friction_compensation_at_reference(coulomb, viscous, smoothing, v, s, tau):
    """:func:`add_friction_compensation` at w = q̇_r = q̇ − s (eq. 15) [rad/s], in place."""
    for j in range(tau.size):
        w = v[j] - s[j]
        tau[j] += coulomb[j] * math.tanh(w / smoothing[j]) + viscous[j] * w


class FrictionCompensation:
    """The friction of a controller's model, added to its torque (module docstring).

    Parameters
    ----------
    robot : the controller's estimated model (its ``joint_friction``).
    smoothing : v_s [rad/s], one value or one per joint, > 0.
    """

    def __init__(self, robot: RobotModel, smoothing: float | np.ndarray) -> None:
        friction = robot.joint_friction
        self.coulomb = np.array(friction.coulomb, dtype=float)
        self.viscous = np.array(friction.viscous, dtype=float)
        self.smoothing = np.broadcast_to(np.asarray(smoothing, dtype=float), (robot.nq,)).copy()
        if not np.all(self.smoothing > 0):
            raise ValueError(f"smoothing velocities must be > 0, got {self.smoothing}")

    def torque(self, velocity: np.ndarray) -> np.ndarray:
        """F̂_c tanh(w/v_s) + b̂ w [N·m] at w [rad/s], a new array (n,)."""
        out = np.zeros(self.coulomb.size)
        self.add(np.asarray(velocity, dtype=float), out)
        return out

    def add(self, velocity: np.ndarray, tau: np.ndarray) -> None:
        """τ += the compensation at w = ``velocity`` [rad/s], in place."""
        add_friction_compensation(self.coulomb, self.viscous, self.smoothing, velocity, tau)

    def add_at_reference(self, v: np.ndarray, s: np.ndarray, tau: np.ndarray) -> None:
        """τ += the compensation at w = q̇_r = q̇ − s [rad/s], in place."""
        add_friction_compensation_at_reference(
            self.coulomb, self.viscous, self.smoothing, v, s, tau
        )


def friction_compensation(
    robot: RobotModel, enabled: bool, smoothing: float | np.ndarray
) -> FrictionCompensation | None:
    """The compensation of ``controller.friction_compensation``, or None when it is off.

    Raises
    ------
    ConfigError
        If it is on but the controller's model states no joint friction (nothing to add).
    """
    if not enabled:
        return None
    friction = robot.joint_friction
    if not (np.any(friction.coulomb > 0) or friction.has_viscous):
        raise ConfigError(
            "controller.friction_compensation",
            "is on, but the controller's model has no joint friction: give "
            "estimates.robot.friction (coulomb, viscous) or a URDF with <dynamics friction "
            "damping>",
        )
    return FrictionCompensation(robot, smoothing)
