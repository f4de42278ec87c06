"""The Pinocchio plant: forward dynamics by ABA with the project's contact law.

The environment's force enters ABA as an external force on the contact frame's parent
joint (``pin.aba(model, data, q, q̇, τ, fext)``): ABA with f_ext = −F̄ at the contact point is
eq. (1), M q̈ + C q̇ + G = τ − Jᵀ F̄, without the Jacobian. One plant evaluation (one RK4
stage) is two Pinocchio calls (forward kinematics, ABA) around one compiled kernel,
:func:`contact_stage`: the contact frame's kinematics from its parent joint's, the contact
law, and −F̄ in the joint frame. That needs a built-in law on a plane
(:func:`~afsmc_pin.contacts.compiled_contact.plane_contact`); any other contact model (a
user plugin, a sphere, a withdrawn plane) is called through its Python ``contact_force``
between the frame and wrench kernels.

Joint friction and armature are the robot's (:mod:`~afsmc_pin.robot.joint_friction`):
armature is in Pinocchio's M (``model.armature``, which ABA uses); Coulomb friction with
stiction and viscous friction are an implicit friction step around the integrator
(:mod:`~afsmc_pin.simulation.joint_friction_step`).
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from afsmc_pin.compiled import kernel
from afsmc_pin.contacts.compiled_contact import plane_contact, plane_contact_parameters
from afsmc_pin.contacts.contact_model import ContactForce, ContactModel
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.simulation.integrators import RK4_WORK_ROWS, get_integrator
from afsmc_pin.simulation.joint_friction_step import (
    friction_step_torque,
    friction_work,
    hold_stuck_joints,
)
from afsmc_pin.simulation.options import SimulationOptions
from afsmc_pin.simulation.plant import (
    FORCE,
    FRAME_ROWS,
    PLANTS,
    POSITION,
    ROTATION,
    STATUS,
    VELOCITY,
    ContactState,
    Plant,
)

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@kernel(inline=True)
def contact_frame_kinematics(
    joint_placement: np.ndarray,
    joint_velocity: np.ndarray,
    frame_in_joint: np.ndarray,
    frame_out: np.ndarray,
) -> None:
    """World placement and linear velocity of the contact frame from its parent joint's.

    With (R_i, p_i) the joint's world placement, (v_i, ω_i) its spatial velocity in its own
    frame and (R_j, p_j) the frame's placement in the joint: R = R_i R_j, x = R_i p_j + p_i,
    ẋ = R_i (v_i + ω_i × p_j) (what ``updateFramePlacement`` and ``getFrameVelocity`` in
    ``LOCAL_WORLD_ALIGNED`` give, in one call).

    Parameters
    ----------
    joint_placement : rows the columns of R_i, then p_i [m], shape (4, 3) (Pinocchio's
        ``SE3`` memory: R column-major, then p).
    joint_velocity : rows v_i [m/s] and ω_i [rad/s], shape (2, 3) (Pinocchio's ``Motion``).
    frame_in_joint : [R_j | p_j] row by row, shape (12,).
    frame_out : rows x, ẋ, then R, written in place, shape (5, 3).
    """
    wx, wy, wz = joint_velocity[1, 0], joint_velocity[1, 1], joint_velocity[1, 2]
    px, py, pz = frame_in_joint[3], frame_in_joint[7], frame_in_joint[11]
    # v_i + ω_i × p_j, the frame origin's velocity in the joint frame.
    local_x = joint_velocity[0, 0] + (wy * pz - wz * py)
    local_y = joint_velocity[0, 1] + (wz * px - wx * pz)
    local_z = joint_velocity[0, 2] + (wx * py - wy * px)
    for i in range(3):
        r0, r1, r2 = joint_placement[0, i], joint_placement[1, i], joint_placement[2, i]
        frame_out[0, i] = r0 * px + r1 * py + r2 * pz + joint_placement[3, i]
        frame_out[1, i] = r0 * local_x + r1 * local_y + r2 * local_z
        for j in range(3):
            frame_out[2 + i, j] = (
                r0 * frame_in_joint[j] + r1 * frame_in_joint[4 + j] + r2 * frame_in_joint[8 + j]
            )


@kernel(inline=True)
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
    frame_in_joint : [R_j | p_j] row by row, the frame's placement in the parent joint,
        shape (12,).
    wrench_out : (f, τ) in the joint frame, written in place, shape (6,).
    """
    fx, fy, fz = force_on_environment[0], force_on_environment[1], force_on_environment[2]
    # −F̄ in the contact frame: Rᵀ (−F̄).
    local_x = -(rotation_world[0, 0] * fx + rotation_world[1, 0] * fy + rotation_world[2, 0] * fz)
    local_y = -(rotation_world[0, 1] * fx + rotation_world[1, 1] * fy + rotation_world[2, 1] * fz)
    local_z = -(rotation_world[0, 2] * fx + rotation_world[1, 2] * fy + rotation_world[2, 2] * fz)
    for i in range(3):
        wrench_out[i] = (
            frame_in_joint[4 * i] * local_x
            + frame_in_joint[4 * i + 1] * local_y
            + frame_in_joint[4 * i + 2] * local_z
        )
    px, py, pz = frame_in_joint[3], frame_in_joint[7], frame_in_joint[11]
    wrench_out[3] = py * wrench_out[2] - pz * wrench_out[1]
    wrench_out[4] = pz * wrench_out[0] - px * wrench_out[2]
    wrench_out[5] = px * wrench_out[1] - py * wrench_out[0]


@kernel
def frame_wrench_on_joint(
    frame: np.ndarray, frame_in_joint: np.ndarray, wrench_out: np.ndarray
) -> None:
    """:func:`contact_wrench_on_joint` of a contact state's frame (R and F̄ rows), shape (7, 3)."""
    contact_wrench_on_joint(frame[2:5], frame[5], frame_in_joint, wrench_out)


#: entries of the frame's placement in its joint ahead of the contact in a stage's constants
FRAME_IN_JOINT_SIZE = 12


@kernel
def contact_stage(
    joint_placement: np.ndarray,
    joint_velocity: np.ndarray,
    constants: np.ndarray,
    frame_out: np.ndarray,
    wrench_out: np.ndarray,
) -> None:
    """One stage's contact: frame kinematics, F̄ of a built-in law on a plane, −F̄ on the joint.

    :func:`contact_frame_kinematics`, then
    :func:`~afsmc_pin.contacts.compiled_contact.plane_contact`, then
    :func:`contact_wrench_on_joint`, in one compiled call.

    Parameters
    ----------
    joint_placement, joint_velocity : as in :func:`contact_frame_kinematics`.
    constants : [R_j | p_j] row by row (12 entries), then the plane and the law
        (``plane_contact_parameters``).
    frame_out : the contact state's frame (:data:`~afsmc_pin.simulation.plant.FRAME_ROWS`:
        x, ẋ, R (3 rows), F̄ [N], then (δ [m], in contact 1/0, 0)), written in place,
        shape (7, 3).
    wrench_out : as in :func:`contact_wrench_on_joint`.
    """
    frame_in_joint = constants[:FRAME_IN_JOINT_SIZE]
    contact_frame_kinematics(joint_placement, joint_velocity, frame_in_joint, frame_out)
    plane_contact(
        constants[FRAME_IN_JOINT_SIZE:], frame_out[0], frame_out[1], frame_out[5], frame_out[6]
    )
    contact_wrench_on_joint(frame_out[2:5], frame_out[5], frame_in_joint, wrench_out)


def _contiguous_view(first: np.ndarray, second: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """One view of two arrays of Pinocchio's that lie one after the other in its memory.

    ``first`` (column-major or a vector) and ``second`` (a vector) as consecutive rows of
    ``shape``; raises if they are not laid out that way (a Pinocchio build we do not know).
    """
    size = first.size * first.itemsize
    start = first.__array_interface__["data"][0]
    if (
        not first.flags.f_contiguous
        or second.__array_interface__["data"][0] != start + size
        or first.size + second.size != shape[0] * shape[1]
    ):
        raise RuntimeError(
            "Pinocchio's joint placement or velocity is not laid out as (R, p) or (v, ω) in "
            "one block of memory; this plant needs it"
        )
    return np.lib.stride_tricks.as_strided(
        first, shape=shape, strides=(shape[1] * first.itemsize, first.itemsize)
    )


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
        self._jacobian_data: pin.Data | None = None  # for contact_jacobian, made on first use
        #: whether q must be turned into Pinocchio's configuration vector (continuous joints)
        self._continuous = robot.joint_coordinates.has_continuous
        frame = model.frames[contact_frame_id]
        self._parent_joint = frame.parentJoint
        #: [R_j | p_j] row by row: the contact frame's placement in its parent joint, (12,)
        self._frame_in_joint = np.array(frame.placement.homogeneous[:3]).ravel()
        # External forces of ABA (joint frames), zero except at the contact frame's joint.
        self._fext = pin.StdVec_Force()
        for _ in range(model.njoints):
            self._fext.append(pin.Force.Zero())
        # Views into Pinocchio's memory, taken once (each access to data.oMi[...] costs a
        # Python object): they follow every forwardKinematics and aba.
        self._contact_wrench = self._fext[self._parent_joint].vector
        joint_placement, joint_velocity = data.oMi[self._parent_joint], data.v[self._parent_joint]
        self._joint_kinematics = (
            _contiguous_view(joint_placement.rotation, joint_placement.translation, (4, 3)),
            _contiguous_view(joint_velocity.linear, joint_velocity.angular, (2, 3)),
        )
        #: the contact state's frame (see :data:`~afsmc_pin.simulation.plant.FRAME_ROWS`)
        self._frame = np.zeros((FRAME_ROWS, 3))
        self._frame_position, self._frame_velocity = self._frame[POSITION], self._frame[VELOCITY]
        self._frame_rotation = self._frame[ROTATION]
        for view in (self._frame_position, self._frame_velocity):  # handed to the contact law
            view.flags.writeable = False
        #: the integrator's scratch (rows as the integrator needs; RK4: see ``rk4_step``)
        self.integration_work = np.zeros((RK4_WORK_ROWS, robot.nq))
        #: (q_k, q̇_k), the state of the integrator's current stage: rows of integration_work
        self.integration_stage = (self.integration_work[2], self.integration_work[3])
        self._jacobian_at = self.contact_jacobian
        #: the contact state whose −F̄ ABA's external forces hold (its stage ran last), if any
        self._wrench_of: ContactState | None = None
        friction = robot.joint_friction
        #: F_c, F_s [N·m] and b [N·m·s/rad] of the joints, or None without joint friction
        self._joint_friction = (
            (np.array(friction.coulomb), np.array(friction.static), np.array(friction.viscous))
            if friction.dry or friction.has_viscous
            else None
        )
        #: the last step's dry friction f [N·m], f + B v⁺ [N·m] and sets (0: the joint sticks)
        self.friction_torque, self.held_friction = np.zeros(robot.nq), np.zeros(robot.nq)
        self.friction_state = np.zeros(robot.nq)
        self._friction_work, self._friction_indices = friction_work(robot.nq)
        self._bind(contact_model)
        self._load_kernels()

    def _load_kernels(self) -> None:
        """Load the step's compiled kernels now rather than in the first control steps.

        numba loads a kernel from its disk cache at its first call (milliseconds each: a
        late first step in a real-time loop). One step from rest at q = 0 with τ = 0 does
        it; its result is dropped and every buffer it writes is rewritten by the next
        evaluation. Only for a compiled contact: a plugin's ``contact_force`` is not called.
        """
        if self._compiled:
            zeros = np.zeros(self.robot.nq)
            self.step(zeros, zeros, zeros, 1e-3, self.contact_state(zeros, zeros))

    @property
    def contact_model(self) -> ContactModel:
        """The true environment; setting it (an environment event) re-binds the stage kernel."""
        return self._contact_model

    @contact_model.setter
    def contact_model(self, model: ContactModel) -> None:
        self._contact_model = model
        if hasattr(self, "_frame"):  # not during Plant.__init__: bound at the end of ours
            self._bind(model)

    @property
    def compiled_contact(self) -> bool:
        """Whether :func:`contact_stage` evaluates the law (a built-in law on a plane)."""
        return self._compiled

    def _bind(self, model: ContactModel) -> None:
        """Choose the stage: one kernel for a built-in law on a plane, else the Python law.

        The law's parameters are read here, once: a changed environment is a new model.
        """
        parameters = plane_contact_parameters(model)
        self._compiled = parameters is not None
        if parameters is None:
            self._stage: Callable[[], None] = self._python_stage
        else:
            self._stage = functools.partial(
                contact_stage,
                *self._joint_kinematics,
                np.concatenate((self._frame_in_joint, parameters)),
                self._frame,
                self._contact_wrench,
            )
        self._python_contact: ContactForce | None = None
        self.stage_acceleration = self._stage_acceleration()

    def _stage_acceleration(self) -> Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]:
        """``stage_acceleration(q, q̇, τ)``: :meth:`acceleration` without a contact state.

        Forward kinematics, the stage, ABA: what an integrator calls at each stage, with the
        plant's model, data and stage bound once (re-bound with the contact model).
        """
        model, data, fext, stage = self._model, self._data, self._fext, self._stage
        forward_kinematics, aba = pin.forwardKinematics, pin.aba
        continuous, configuration_of = self._continuous, self.robot.configuration
        plant = self

        def stage_acceleration(q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
            configuration = configuration_of(q) if continuous else q
            forward_kinematics(model, data, configuration, v)
            stage()
            plant._wrench_of = None
            return aba(model, data, configuration, v, tau, fext)

        return stage_acceleration

    def _python_stage(self) -> None:
        """:func:`contact_stage` with the model's Python ``contact_force`` as the law."""
        frame = self._frame
        contact_frame_kinematics(*self._joint_kinematics, self._frame_in_joint, frame)
        contact = self.contact_model.contact_force(self._frame_position, self._frame_velocity)
        self._python_contact = contact
        frame[FORCE] = contact.force_on_environment
        frame[STATUS, 0] = contact.penetration
        frame[STATUS, 1] = 1.0 if contact.in_contact else 0.0
        frame_wrench_on_joint(frame, self._frame_in_joint, self._contact_wrench)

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
        """Contact-frame kinematics and F̄ at (q, v): a copy of the plant's frame buffer.

        The Jacobian is computed at its first read, from a copy of q.
        """
        configuration = self.robot.configuration(q) if self._continuous else q
        pin.forwardKinematics(self._model, self._data, configuration, v)
        self._stage()
        state = ContactState.of_frame(
            self._frame.copy(), self._jacobian_at, configuration.copy(), self._python_contact
        )
        self._wrench_of = state
        return state

    def contact_jacobian(self, configuration: np.ndarray) -> np.ndarray:
        """World-aligned linear Jacobian of the contact frame at a configuration vector, (3, n).

        Computed on its own Pinocchio data: the contact state defers it to its first read,
        when the plant's data may hold a later state.
        """
        if self._jacobian_data is None:
            self._jacobian_data = self._model.createData()
        return pin.computeFrameJacobian(
            self._model, self._jacobian_data, configuration, self.frame_id, _LWA
        )[:3]

    def acceleration(
        self, q: np.ndarray, v: np.ndarray, tau: np.ndarray, contact: ContactState | None = None
    ) -> np.ndarray:
        """Joint accelerations q̈ = ABA(q, q̇, τ, f_ext = −F̄) [rad/s^2], eq. (1).

        Without joint friction (set-valued, applied by :meth:`step`).

        Returns Pinocchio's own buffer (``data.ddq``), overwritten by the next call of this
        plant: copy it to keep it.

        Parameters
        ----------
        q, v : joint state [rad], [rad/s].
        tau : joint torques [N·m].
        contact : the contact state at exactly (q, v) if already computed (reused, not redone).
        """
        if contact is None:
            return self.stage_acceleration(q, v, tau)
        configuration = self.robot.configuration(q) if self._continuous else q
        if contact is not self._wrench_of:  # else ABA's f_ext is still the one of its stage
            frame_wrench_on_joint(contact.frame, self._frame_in_joint, self._contact_wrench)
            self._wrench_of = contact
        return pin.aba(self._model, self._data, configuration, v, tau, self._fext)

    def step(
        self,
        q: np.ndarray,
        v: np.ndarray,
        tau: np.ndarray,
        h: float,
        contact: ContactState | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """One step of the configured integrator (see :mod:`afsmc_pin.simulation.integrators`).

        With joint friction, the implicit friction step around it
        (:mod:`~afsmc_pin.simulation.joint_friction_step`): the friction torque f + B v⁺ of
        the step (:attr:`held_friction`; the dry part in :attr:`friction_torque`, and
        :attr:`friction_state`: 0 where a joint sticks) is held with τ over the step, then the
        stuck joints' velocities are set to 0. (:meth:`acceleration` is q̈ without it.)
        """
        if self._joint_friction is None:
            return self.integrate(self, q, v, tau, h, contact)
        coulomb, static, viscous = self._joint_friction
        first = np.array(self.acceleration(q, v, tau, contact))
        configuration = self.robot.configuration(q) if self._continuous else q
        M_inv = pin.computeMinverse(self._model, self._data, configuration)
        work, indices, state = self._friction_work, self._friction_indices, self.friction_state
        friction_step_torque(
            M_inv, v, first, h, coulomb, static, viscous, self.friction_torque,
            self.held_friction, state, work, indices,
        )  # fmt: skip
        q_next, v_next = self.integrate(self, q, v, tau - self.held_friction, h, contact, first)
        hold_stuck_joints(M_inv, state, v_next, work, indices)
        return q_next, v_next
