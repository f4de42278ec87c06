"""Joint friction and armature of a robot model: what the URDF says, what a config changes.

Per joint j (units of a revolute joint; a prismatic one has N, N·s/m and kg):

- ``coulomb`` F_c,j [N·m]: the sliding (kinetic) friction torque, −F_c sign(q̇_j);
- ``static`` F_s,j ≥ F_c,j [N·m]: the breakaway (stiction) torque, the most a joint at
  rest resists;
- ``viscous`` b_j [N·m·s/rad]: the torque −b_j q̇_j;
- ``armature`` I_a,j [kg·m²]: the rotor inertia reflected through the gear, which adds to
  the diagonal of the joint-space inertia M. It is Pinocchio's ``model.armature``, which
  ``crba``, ``rnea`` and ``aba`` add to M's diagonal (Pinocchio 3 and later; the tests check
  it against M + diag(I_a)).

A URDF's ``<dynamics damping="b" friction="F"/>`` gives b and F_c = F_s = F (Pinocchio's
parser reads them into ``model.damping`` and ``model.friction``); URDF has no armature
(0). A config value replaces the URDF's: one number for every joint, a list of one per
joint, or a mapping joint name → value (the joints it leaves out keep the URDF's).
:func:`apply_joint_dynamics` writes the result into the model (``model.friction`` = F_c,
``model.damping`` = b, ``model.armature``) and its :class:`JointFriction`, which is what the
plants (and a controller's friction compensation) read.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from afsmc_pin.exceptions import ConfigError

if TYPE_CHECKING:
    from afsmc_pin.robot.robot_model import RobotModel

#: A config value of a per-joint quantity: one for every joint, one per joint, or by name.
JointValues = float | Sequence[float] | np.ndarray | Mapping[str, float]


def _frozen(values: np.ndarray) -> np.ndarray:
    array = np.array(values, dtype=float)
    array.flags.writeable = False
    return array


@dataclass(frozen=True)
class JointFriction:
    """Friction torques of every joint, in the robot's joint order (read-only arrays).

    Attributes
    ----------
    coulomb : F_c [N·m], (n,).
    static : F_s ≥ F_c [N·m], (n,).
    viscous : b [N·m·s/rad], (n,).
    """

    coulomb: np.ndarray
    static: np.ndarray
    viscous: np.ndarray

    def __post_init__(self) -> None:
        for name in ("coulomb", "static", "viscous"):
            object.__setattr__(self, name, _frozen(getattr(self, name)))

    @classmethod
    def none(cls, n: int) -> JointFriction:
        """No friction on ``n`` joints."""
        zeros = np.zeros(n)
        return cls(zeros, zeros, zeros)

    @property
    def dry(self) -> bool:
        """Whether some joint has Coulomb or static friction (F_s > 0)."""
        return bool(np.any(self.static > 0))

    @property
    def has_viscous(self) -> bool:
        """Whether some joint has viscous friction (b > 0)."""
        return bool(np.any(self.viscous > 0))

    def torque(self, v: np.ndarray, smoothing_velocity: float) -> np.ndarray:
        """F_c tanh(q̇/v_s) + b q̇ [N·m], (n,): the friction a joint at q̇ [rad/s] feels.

        A smooth stand-in for the set-valued F_c sign(q̇) (a compensation, a torque budget),
        not the plant's law (:mod:`~afsmc_pin.simulation.joint_friction_step`).
        """
        v = np.asarray(v, dtype=float)
        return self.coulomb * np.tanh(v / smoothing_velocity) + self.viscous * v


def joint_values(
    value: JointValues | None, robot: RobotModel, default: np.ndarray, key: str
) -> np.ndarray:
    """One finite value ≥ 0 per joint of ``robot`` from a config value; None gives ``default``.

    Parameters
    ----------
    value : a number (every joint), a list (one per joint, in order) or a mapping joint
        name → value (the others keep ``default``).
    robot : the robot whose joints the values are for.
    default : the values of the joints the config does not set, (n,).
    key : the config key, for errors.
    """
    names = robot.joint_names
    values = np.array(default, dtype=float)
    if value is None:
        return values
    if isinstance(value, Mapping):
        unknown = [name for name in value if name not in names]
        if unknown:
            raise ConfigError(
                key, f"joints {unknown} are not joints of the robot (joints: {', '.join(names)})"
            )
        for name, item in value.items():
            values[names.index(name)] = _number(item, f"{key}.{name}")
    elif isinstance(value, (Sequence, np.ndarray)) and not isinstance(value, str):
        if len(value) != len(names):
            raise ConfigError(
                key,
                f"has {len(value)} values, {len(names)} needed (one per joint, in order: "
                f"{', '.join(names)}), or give one value for every joint",
            )
        values[:] = [_number(item, key) for item in value]
    else:
        values[:] = _number(value, key)
    return values


def _number(value: Any, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(key, f"must be a number, got {value!r}")
    if not (np.isfinite(value) and value >= 0):
        raise ConfigError(key, f"must be finite and >= 0, got {value!r}")
    return float(value)


def apply_joint_dynamics(
    robot: RobotModel,
    coulomb: JointValues | None = None,
    static: JointValues | None = None,
    viscous: JointValues | None = None,
    armature: JointValues | None = None,
    key: str = "robot",
) -> None:
    """Set the joint friction and armature of ``robot`` (in place) from config values.

    Each value left out (None) keeps what the robot has (its URDF's ``<dynamics>``, no
    armature); ``static`` left out is the resulting ``coulomb``, joint by joint where a
    mapping names only some joints.

    Parameters
    ----------
    robot : the robot model to change.
    coulomb, static, viscous : config values (:func:`joint_values`) [N·m], [N·m], [N·m·s/rad].
    armature : config value [kg·m²].
    key : the config section, for errors (``robot`` or ``estimates.robot``).

    Raises
    ------
    ConfigError
        If a value is negative or not finite, names a joint the robot has not, has the wrong
        length, or a static torque is below the Coulomb one.
    """
    current = robot.joint_friction
    new_coulomb = joint_values(coulomb, robot, current.coulomb, f"{key}.friction.coulomb")
    # Static defaults to the (new) Coulomb level where it was equal to the old one.
    static_default = np.where(current.static == current.coulomb, new_coulomb, current.static)
    new_static = joint_values(static, robot, static_default, f"{key}.friction.static")
    below = np.flatnonzero(new_static < new_coulomb)
    if below.size:
        j = int(below[0])
        raise ConfigError(
            f"{key}.friction.static",
            f"joint '{robot.joint_names[j]}' breaks away at {new_static[j]:g}, below its "
            f"Coulomb friction {new_coulomb[j]:g}: the static (breakaway) torque must be >= "
            "the Coulomb (sliding) one",
        )
    new_viscous = joint_values(viscous, robot, current.viscous, f"{key}.friction.viscous")
    model = robot.model
    model.armature[:] = joint_values(armature, robot, np.array(model.armature), f"{key}.armature")
    model.friction[:] = new_coulomb
    model.damping[:] = new_viscous
    robot.joint_friction = JointFriction(new_coulomb, new_static, new_viscous)
