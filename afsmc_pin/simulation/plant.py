"""The true robot in contact with the true environment: forward dynamics by Pinocchio ABA."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin

from afsmc_pin.contacts.contact_model import ContactForce, ContactModel
from afsmc_pin.robot.robot_model import RobotModel

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class ContactState(NamedTuple):
    """Contact point kinematics and the environment's force at one plant state.

    Attributes
    ----------
    position_world : contact frame position [m], shape (3,).
    velocity_world : contact frame linear velocity [m/s], shape (3,).
    jacobian_linear : world-aligned linear Jacobian of the contact frame, shape (3, n).
    contact : the contact model's force F̄ and penetration.
    rotation_world : contact frame orientation, shape (3, 3).
    """

    position_world: np.ndarray
    velocity_world: np.ndarray
    jacobian_linear: np.ndarray
    contact: ContactForce
    rotation_world: np.ndarray


class Plant:
    """Eq. (1): M q̈ + C q̇ + G = τ − Jᵀ F̄, with F̄ from the contact model at the tool frame.

    Parameters
    ----------
    robot : the true robot.
    contact_frame_id : frame at which the environment acts (the task frame).
    contact_model : the true environment.
    """

    def __init__(self, robot: RobotModel, contact_frame_id: int, contact_model: ContactModel):
        self.robot = robot
        self.frame_id = contact_frame_id
        self.contact_model = contact_model
        self._data = robot.model.createData()

    @property
    def nq(self) -> int:
        """Number of joints."""
        return self.robot.nq

    def contact_state(self, q: np.ndarray, v: np.ndarray) -> ContactState:
        """Contact-frame kinematics and F̄ at (q, v)."""
        model, data = self.robot.model, self._data
        pin.forwardKinematics(model, data, self.robot.configuration(q), v)
        pin.computeJointJacobians(model, data)
        placement = pin.updateFramePlacement(model, data, self.frame_id)
        jacobian = pin.getFrameJacobian(model, data, self.frame_id, _LWA)[:3]
        position = np.array(placement.translation)
        velocity = jacobian @ v
        contact = self.contact_model.contact_force(position, velocity)
        return ContactState(position, velocity, jacobian, contact, np.array(placement.rotation))

    def acceleration(
        self, q: np.ndarray, v: np.ndarray, tau: np.ndarray, contact: ContactState | None = None
    ) -> tuple[np.ndarray, ContactState]:
        """Joint accelerations q̈ = ABA(q, q̇, τ − Jᵀ F̄) and the contact state used.

        Parameters
        ----------
        q, v : joint state [rad], [rad/s].
        tau : joint torques [N·m].
        contact : the contact state at exactly (q, v) if already computed (reused, not redone).
        """
        if contact is None:
            contact = self.contact_state(q, v)
        tau_total = tau - contact.jacobian_linear.T @ contact.contact.force_on_environment
        a = pin.aba(self.robot.model, self._data, self.robot.configuration(q), v, tau_total)
        return np.array(a), contact
