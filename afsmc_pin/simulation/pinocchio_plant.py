"""The Pinocchio plant: forward dynamics by ABA with the project's contact law.

The environment's force enters ABA as an external force on the contact frame's parent
joint (``pin.aba(model, data, q, q̇, τ, fext)``): ABA with f_ext = −F̄ at the contact point is
eq. (1), M q̈ + C q̇ + G = τ − Jᵀ F̄, without the Jacobian. One plant evaluation (one RK4
stage) is four Pinocchio calls (forward kinematics, the frame placement, the frame velocity,
ABA), the contact law, and one compiled kernel that expresses −F̄ in the joint frame.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from afsmc_pin.compiled import kernel
from afsmc_pin.contacts.contact_model import ContactForce, ContactModel
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.simulation.integrators import get_integrator
from afsmc_pin.simulation.plant import PLANTS, ContactState, Plant

if TYPE_CHECKING:
    from afsmc_pin.simulation.simulator import SimulationOptions

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@kernel
def contact_wrench_on_joint(
    rotation_world: np.ndarray,
    force_on_environment: np.ndarray,
    frame_in_joint: np.ndarray,
    wrench_out: np.ndarray,
) -> None:
    """The robot's share of eq. (1), −F̄ at the contact point, as a wrench in the joint frame.

    With R the contact frame's world orientation, (R_j, p_j) its placement in the parent
    joint: f = R_j Rᵀ (−F̄) [N] and τ = p_j × f [N·m] about the joint origin (the contact
    point is the frame origin). ABA with this f_ext at the joint gives the same q̈ as
    τ − Jᵀ F̄ (``tests/test_pinocchio_plant.py`` checks it).

    Parameters
    ----------
    rotation_world : R, contact frame orientation in the world, shape (3, 3).
    force_on_environment : F̄ [N], world frame, shape (3,).
    frame_in_joint : [R_j | p_j], the frame's placement in the parent joint, shape (3, 4).
    wrench_out : (f, τ) in the joint frame, written in place, shape (6,).
    """
    # −F̄ in the contact frame: Rᵀ (−F̄).
    local = np.empty(3)
    for i in range(3):
        local[i] = -(
            rotation_world[0, i] * force_on_environment[0]
            + rotation_world[1, i] * force_on_environment[1]
            + rotation_world[2, i] * force_on_environment[2]
        )
    for i in range(3):
        wrench_out[i] = (
            frame_in_joint[i, 0] * local[0]
            + frame_in_joint[i, 1] * local[1]
            + frame_in_joint[i, 2] * local[2]
        )
    wrench_out[3] = frame_in_joint[1, 3] * wrench_out[2] - frame_in_joint[2, 3] * wrench_out[1]
    wrench_out[4] = frame_in_joint[2, 3] * wrench_out[0] - frame_in_joint[0, 3] * wrench_out[2]
    wrench_out[5] = frame_in_joint[0, 3] * wrench_out[1] - frame_in_joint[1, 3] * wrench_out[0]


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
        model = robot.model
        self._model = model
        self._data = data = model.createData()
        #: whether q must be turned into Pinocchio's configuration vector (continuous joints)
        self._continuous = robot.joint_coordinates.has_continuous
        frame = model.frames[contact_frame_id]
        self._parent_joint = frame.parentJoint
        #: [R_j | p_j]: the contact frame's placement in its parent joint, (3, 4)
        self._frame_in_joint = np.array(frame.placement.homogeneous[:3])
        # External forces of ABA (joint frames), zero except at the contact frame's joint.
        self._fext = pin.StdVec_Force()
        for _ in range(model.njoints):
            self._fext.append(pin.Force.Zero())
        # Views into Pinocchio's memory, taken once (each access to data.oMf[...] costs a
        # Python object): they follow every forwardKinematics / updateFramePlacement / aba.
        self._contact_wrench = self._fext[self._parent_joint].vector
        self._frame_position = data.oMf[contact_frame_id].translation
        self._frame_rotation = data.oMf[contact_frame_id].rotation
        for view in (self._frame_position, self._frame_rotation):
            view.flags.writeable = False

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
        configuration = self.robot.configuration(q)
        velocity, contact = self._frame_contact(configuration, v)
        model, data = self._model, self._data
        pin.computeJointJacobians(model, data)
        jacobian = pin.getFrameJacobian(model, data, self.frame_id, _LWA)[:3]
        return ContactState(
            self._frame_position.copy(), velocity, jacobian, contact, self._frame_rotation.copy()
        )

    def acceleration(
        self, q: np.ndarray, v: np.ndarray, tau: np.ndarray, contact: ContactState | None = None
    ) -> np.ndarray:
        """Joint accelerations q̈ = ABA(q, q̇, τ, f_ext = −F̄) [rad/s^2], eq. (1).

        Returns Pinocchio's own buffer (``data.ddq``), overwritten by the next call of this
        plant: copy it to keep it.

        Parameters
        ----------
        q, v : joint state [rad], [rad/s].
        tau : joint torques [N·m].
        contact : the contact state at exactly (q, v) if already computed (reused, not redone).
        """
        configuration = self.robot.configuration(q) if self._continuous else q
        if contact is None:
            force = self._frame_contact(configuration, v)[1].force_on_environment
            rotation = self._frame_rotation
        else:
            force = contact.contact.force_on_environment
            rotation = contact.rotation_world
        contact_wrench_on_joint(rotation, force, self._frame_in_joint, self._contact_wrench)
        return pin.aba(self._model, self._data, configuration, v, tau, self._fext)

    def _frame_contact(
        self, configuration: np.ndarray, v: np.ndarray
    ) -> tuple[np.ndarray, ContactForce]:
        """Kinematics of the contact frame at a configuration vector and q̇, and F̄ there.

        Leaves the frame's placement in ``self._frame_position`` / ``self._frame_rotation``;
        returns its world linear velocity [m/s] and the contact model's force.
        """
        model, data = self._model, self._data
        pin.forwardKinematics(model, data, configuration, v)
        pin.updateFramePlacement(model, data, self.frame_id)
        velocity = pin.getFrameVelocity(model, data, self.frame_id, _LWA).linear
        return velocity, self.contact_model.contact_force(self._frame_position, velocity)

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
