"""The Pinocchio plant: forward dynamics by ABA with the project's contact law."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from afsmc_pin.contacts.contact_model import ContactModel
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.simulation.integrators import get_integrator
from afsmc_pin.simulation.plant import PLANTS, ContactState, Plant

if TYPE_CHECKING:
    from afsmc_pin.simulation.simulator import SimulationOptions

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@PLANTS.register("pinocchio")
class PinocchioPlant(Plant):
    """Eq. (1): M q̈ + C q̇ + G = τ − Jᵀ F̄, with F̄ from the contact model at the tool frame.

    Parameters
    ----------
    robot : the true robot.
    contact_frame_id : frame at which the environment acts (the task frame).
    contact_model : the true environment.
    integrator : name of the fixed-step integrator (``simulation.integrator``).
    """

    def __init__(
        self,
        robot: RobotModel,
        contact_frame_id: int,
        contact_model: ContactModel,
        integrator: str = "rk4",
    ):
        super().__init__(robot, contact_frame_id, contact_model)
        self.integrate = get_integrator(integrator)
        self._data = robot.model.createData()

    @classmethod
    def from_options(
        cls,
        robot: RobotModel,
        contact_frame_id: int,
        contact_model: ContactModel,
        options: SimulationOptions,
    ) -> PinocchioPlant:
        """The plant with the integrator of ``simulation.integrator``."""
        return cls(robot, contact_frame_id, contact_model, options.integrator)

    def contact_state(self, q: np.ndarray, v: np.ndarray) -> ContactState:
        """Contact-frame kinematics and F̄ at (q, v)."""
        placement, jacobian, velocity = self._frame_kinematics(self.robot.configuration(q), v)
        position = np.array(placement.translation)
        contact = self.contact_model.contact_force(position, velocity)
        return ContactState(position, velocity, jacobian, contact, np.array(placement.rotation))

    def acceleration(
        self, q: np.ndarray, v: np.ndarray, tau: np.ndarray, contact: ContactState | None = None
    ) -> np.ndarray:
        """Joint accelerations q̈ = ABA(q, q̇, τ − Jᵀ F̄) [rad/s^2], eq. (1).

        Parameters
        ----------
        q, v : joint state [rad], [rad/s].
        tau : joint torques [N·m].
        contact : the contact state at exactly (q, v) if already computed (reused, not redone).
        """
        configuration = self.robot.configuration(q)
        if contact is None:
            placement, jacobian, velocity = self._frame_kinematics(configuration, v)
            force = self.contact_model.contact_force(placement.translation, velocity)
            force_on_environment = force.force_on_environment
        else:
            jacobian = contact.jacobian_linear
            force_on_environment = contact.contact.force_on_environment
        tau_total = tau - jacobian.T @ force_on_environment
        # aba returns Pinocchio's own buffer (data.ddq), overwritten by the next call: copy.
        return np.array(pin.aba(self.robot.model, self._data, configuration, v, tau_total))

    def _frame_kinematics(
        self, configuration: np.ndarray, v: np.ndarray
    ) -> tuple[pin.SE3, np.ndarray, np.ndarray]:
        """The contact frame at a configuration vector and q̇.

        Returns its placement (Pinocchio's, not a copy), its world-aligned linear Jacobian
        (3, n) and its linear velocity J q̇ [m/s].
        """
        model, data = self.robot.model, self._data
        pin.forwardKinematics(model, data, configuration, v)
        pin.computeJointJacobians(model, data)
        placement = pin.updateFramePlacement(model, data, self.frame_id)
        jacobian = pin.getFrameJacobian(model, data, self.frame_id, _LWA)[:3]
        return placement, jacobian, jacobian @ v

    def step(
        self,
        q: np.ndarray,
        v: np.ndarray,
        tau: np.ndarray,
        h: float,
        contact: ContactState | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """One step of the configured integrator (see :mod:`afsmc_pin.simulation.integrators`)."""
        return self.integrate(self, q, v, tau, h, contact)
