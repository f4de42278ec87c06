"""The plant interface: the true robot in contact with the true environment.

The simulator only measures a plant (:meth:`Plant.contact_state`) and advances it
(:meth:`Plant.step`); it does not know which physics engine is behind it. Plants register
under a name (``simulation.plant``): ``pinocchio`` (ABA with the project's contact law) and
``mujoco`` (MuJoCo's rigid-body dynamics, the project's or MuJoCo's own contact).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any

import numpy as np

from afsmc_pin.contacts.contact_model import ContactForce, ContactModel
from afsmc_pin.registry import Registry
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.simulation.options import SimulationOptions

#: Rows of a contact state's :attr:`ContactState.frame`, shape (FRAME_ROWS, 3): the contact
#: frame's position x [m] (POSITION), linear velocity ẋ [m/s] (VELOCITY), orientation R
#: (ROTATION, 3 rows), F̄ [N] (FORCE), then (δ [m], in contact 1/0, 0) (STATUS); all world.
FRAME_ROWS = 7
POSITION, VELOCITY, FORCE, STATUS = 0, 1, 5, 6
ROTATION = slice(2, 5)


class ContactState:
    """Contact point kinematics and the environment's force at one plant state.

    Attributes
    ----------
    frame : all of it in one array, shape (:data:`FRAME_ROWS`, 3): rows x, ẋ, R, F̄, then
        (δ, in contact 1/0, 0); the attributes below are views of it (the simulator logs
        and guards the frame in one piece).
    position_world : contact frame position [m], shape (3,).
    velocity_world : contact frame linear velocity [m/s], shape (3,).
    jacobian_linear : world-aligned linear Jacobian of the contact frame, shape (3, n).
    contact : the contact model's force F̄ and penetration.
    rotation_world : contact frame orientation, shape (3, 3).

    Parameters
    ----------
    jacobian_linear : the Jacobian, or a function without arguments that computes it: the
        simulator measures a contact state at every control step and never reads it, so a
        plant may defer it to the first read (computed once).
    """

    __slots__ = ("_contact", "_jacobian", "_jacobian_argument", "frame")

    def __init__(
        self,
        position_world: np.ndarray,
        velocity_world: np.ndarray,
        jacobian_linear: np.ndarray | Callable[[], np.ndarray],
        contact: ContactForce,
        rotation_world: np.ndarray,
    ) -> None:
        frame = np.empty((FRAME_ROWS, 3))
        frame[POSITION] = position_world
        frame[VELOCITY] = velocity_world
        frame[ROTATION] = rotation_world
        frame[FORCE] = contact.force_on_environment
        frame[STATUS] = (contact.penetration, 1.0 if contact.in_contact else 0.0, 0.0)
        self.frame = frame
        self._contact: ContactForce | None = contact
        #: the Jacobian, a function without arguments, or one of ``_jacobian_argument``
        self._jacobian: Any = jacobian_linear
        self._jacobian_argument: np.ndarray | None = None

    @classmethod
    def of_frame(
        cls,
        frame: np.ndarray,
        jacobian_at: Callable[[np.ndarray], np.ndarray],
        configuration: np.ndarray,
        contact: ContactForce | None = None,
    ) -> ContactState:
        """A contact state that owns ``frame`` (not copied), the plants' fast constructor.

        Parameters
        ----------
        frame : the state's frame (see :attr:`frame`), shape (:data:`FRAME_ROWS`, 3).
        jacobian_at : ``jacobian_at(configuration)`` gives the Jacobian, at its first read.
        configuration : the plant's configuration vector of this state (not copied).
        contact : the contact model's own result, or None: built from the frame when read.
        """
        state = cls.__new__(cls)
        state.frame = frame
        state._contact = contact
        state._jacobian = jacobian_at
        state._jacobian_argument = configuration
        return state

    @property
    def position_world(self) -> np.ndarray:
        """Contact frame position [m], world, shape (3,)."""
        return self.frame[POSITION]

    @property
    def velocity_world(self) -> np.ndarray:
        """Contact frame linear velocity [m/s], world, shape (3,)."""
        return self.frame[VELOCITY]

    @property
    def rotation_world(self) -> np.ndarray:
        """Contact frame orientation in the world, shape (3, 3)."""
        return self.frame[ROTATION]

    @property
    def contact(self) -> ContactForce:
        """The contact model's force F̄ [N] (world), penetration [m] and whether it pushes."""
        if self._contact is None:
            frame = self.frame
            status = frame[STATUS]
            self._contact = ContactForce(frame[FORCE], float(status[0]), bool(status[1]))
        return self._contact

    @property
    def jacobian_linear(self) -> np.ndarray:
        """World-aligned linear Jacobian of the contact frame, shape (3, n)."""
        if self._jacobian_argument is not None:
            self._jacobian = self._jacobian(self._jacobian_argument)
            self._jacobian_argument = None
        elif callable(self._jacobian):
            self._jacobian = self._jacobian()
        return self._jacobian

    def __repr__(self) -> str:
        """Position, velocity and force (the Jacobian is not computed for it)."""
        return (
            f"ContactState(position_world={self.position_world!r}, "
            f"velocity_world={self.velocity_world!r}, contact={self.contact!r})"
        )


class Plant(ABC):
    """Eq. (1): M q̈ + C q̇ + G = τ − Jᵀ F̄, advanced by some physics engine.

    The state is (q, q̇): joint angles [rad] and velocities [rad/s] of size n, in the order
    of :attr:`RobotModel.joint_names`.

    Attributes
    ----------
    robot : the true robot (its URDF is what the plant is built from).
    frame_id : Pinocchio index of the frame at which the environment acts (the task frame).
    contact_model : the true environment.
    """

    registered_name = ""

    def __init__(self, robot: RobotModel, contact_frame_id: int, contact_model: ContactModel):
        self.robot = robot
        self.frame_id = contact_frame_id
        self.contact_model = contact_model

    @classmethod
    @abstractmethod
    def from_options(
        cls,
        robot: RobotModel,
        contact_frame_id: int,
        contact_model: ContactModel,
        options: SimulationOptions,
    ) -> Plant:
        """Build the plant from the ``simulation`` section of a config."""

    @property
    def nq(self) -> int:
        """Number of joints."""
        return self.robot.nq

    @abstractmethod
    def contact_state(self, q: np.ndarray, v: np.ndarray) -> ContactState:
        """Contact-frame kinematics and the measured F̄ at (q [rad], q̇ [rad/s])."""

    @abstractmethod
    def step(
        self,
        q: np.ndarray,
        v: np.ndarray,
        tau: np.ndarray,
        h: float,
        contact: ContactState | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Advance one plant step of ``h`` [s] with ``tau`` [N·m] held; returns (q, q̇) after it.

        Parameters
        ----------
        q, v : joint state [rad], [rad/s].
        tau : joint torques [N·m], held over the step.
        h : step [s].
        contact : the contact state at exactly (q, v) if already computed (reused, not redone).
        """


PLANTS: Registry[type[Plant]] = Registry("plant", Plant)
