"""The Pinocchio plant's fast path computes eq. (1) exactly as the contact law says.

ABA with the contact force as an external force on the parent joint, the contact frame's
kinematics from the joint's, and the RK4 stages folded by a compiled kernel are checked
against the plain formulation: Pinocchio's own frame functions, q̈ = ABA(q, q̇, τ − Jᵀ F̄)
with the world-aligned frame Jacobian, and the textbook RK4 formula.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from afsmc_pin.contacts import (
    ContactForce,
    ContactModel,
    FrictionalContact,
    FrictionParams,
    KelvinVoigt,
    LinearSpring,
    Plane,
    Sphere,
)
from afsmc_pin.robot import RobotModel, TaskSpace
from afsmc_pin.simulation import PinocchioPlant

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class ConstantPush(ContactModel):
    """A user plugin (not a built-in law): a fixed force whatever the state."""

    def __init__(self, surface, force):
        super().__init__(surface)
        self.force = np.asarray(force, dtype=float)

    @classmethod
    def from_params(cls, params, **context):
        raise NotImplementedError("built directly in tests")

    def contact_force(self, position_world, velocity_world):
        return ContactForce(self.force.copy(), 0.0, True)


@pytest.fixture(scope="module", params=["panda", "kinova"])
def arm(request):
    """(robot, frame name, q, v): the Panda (n = 7) and the Kinova (3 continuous joints)."""
    rng = np.random.default_rng(7)
    if request.param == "panda":
        robot = RobotModel.from_example_robot_data("panda")
        frame = "panda_hand_tcp"
    else:
        robot = RobotModel.from_example_robot_data("kinova")
        frame = "j2s6s200_end_effector"
        assert robot.model.nq > robot.nq  # continuous joints: the configuration is cos/sin
    # A tool frame offset and turned off its joint's axes, so that every term of the
    # transform of the force to the joint frame counts.
    tool = robot.model.frames[robot.model.getFrameId(frame)]
    offset = pin.SE3(pin.rpy.rpyToMatrix(0.4, -0.7, 1.1), np.array([0.03, -0.05, 0.08]))
    robot.model.addFrame(
        pin.Frame("offset_tool", tool.parentJoint, tool.placement * offset, pin.FrameType.OP_FRAME)
    )
    n = robot.nq
    return robot, "offset_tool", rng.uniform(-1.0, 1.0, n), rng.uniform(-1.5, 1.5, n)


def _frame_reference(robot, frame_id, q, v):
    """Position, rotation, linear velocity and linear Jacobian from Pinocchio's frame calls."""
    model, data = robot.model, robot.model.createData()
    configuration = robot.configuration(q)
    pin.forwardKinematics(model, data, configuration, v)
    placement = pin.updateFramePlacement(model, data, frame_id)
    velocity = pin.getFrameVelocity(model, data, frame_id, LWA).linear
    jacobian = pin.computeFrameJacobian(model, data, configuration, frame_id, LWA)[:3]
    return placement.translation.copy(), placement.rotation.copy(), velocity, jacobian


def _contact_models(position):
    """Built-in laws in contact at ``position`` (1 mm into the plane, 5 mm into the ball, sliding) and a user plugin."""
    plane = Plane(position + np.array([0.0, 0.0, 1e-3]), np.array([0.0, 0.0, 1.0]))
    ball = Sphere(position + np.array([0.0, 0.0, -0.05]), 0.055)
    friction = FrictionParams(coulomb=0.3, viscous=2.0, regularization_velocity=1e-3)
    return {
        "linear_spring": LinearSpring(plane, 1e4),
        "kelvin_voigt_friction_on_a_ball": FrictionalContact(KelvinVoigt(ball, 1e4, 5.0), friction),
        "user_plugin": ConstantPush(plane, [3.0, -2.0, 7.0]),
    }


def test_contact_frame_kinematics_match_pinocchio_frame_calls(arm):
    robot, frame, q, v = arm
    frame_id = TaskSpace(robot, frame, ["x", "y", "z"]).frame_id
    plant = PinocchioPlant(robot, frame_id, LinearSpring(Plane(np.zeros(3), np.ones(3)), 1e4))
    state = plant.contact_state(q, v)
    position, rotation, velocity, jacobian = _frame_reference(robot, frame_id, q, v)
    np.testing.assert_allclose(state.position_world, position, rtol=0, atol=1e-14)
    np.testing.assert_allclose(state.rotation_world, rotation, rtol=0, atol=1e-14)
    np.testing.assert_allclose(state.velocity_world, velocity, rtol=0, atol=1e-13)
    np.testing.assert_allclose(state.velocity_world, jacobian @ v, rtol=0, atol=1e-13)
    np.testing.assert_allclose(state.jacobian_linear, jacobian, rtol=0, atol=1e-14)


@pytest.mark.parametrize("law", ["linear_spring", "kelvin_voigt_friction_on_a_ball", "user_plugin"])
def test_external_force_aba_is_aba_of_tau_minus_jacobian_transpose_force(arm, law):
    """Eq. (1): ABA with f_ext = −F̄ at the contact point gives ABA(q, q̇, τ − Jᵀ F̄) to 1e-12."""
    robot, frame, q, v = arm
    frame_id = TaskSpace(robot, frame, ["x", "y", "z"]).frame_id
    position, _, velocity, jacobian = _frame_reference(robot, frame_id, q, v)
    contact_model = _contact_models(position)[law]
    force = contact_model.contact_force(position, velocity)
    assert force.in_contact and np.linalg.norm(force.force_on_environment) > 1.0
    tau = np.random.default_rng(1).uniform(-5.0, 5.0, robot.nq)
    reference_data = robot.model.createData()
    expected = pin.aba(
        robot.model,
        reference_data,
        robot.configuration(q),
        v,
        tau - jacobian.T @ force.force_on_environment,
    ).copy()
    plant = PinocchioPlant(robot, frame_id, contact_model)
    scale = np.max(np.abs(expected))
    np.testing.assert_allclose(plant.acceleration(q, v, tau), expected, rtol=0, atol=1e-12 * scale)
    # The same through a contact state measured first (the simulator's first RK4 stage).
    contact = plant.contact_state(q, v)
    np.testing.assert_allclose(contact.contact.force_on_environment, force.force_on_environment)
    reused = plant.acceleration(q, v, tau, contact)
    np.testing.assert_allclose(reused, expected, rtol=0, atol=1e-12 * scale)


def test_rk4_step_is_the_classical_formula_and_reuses_the_measured_contact(arm):
    robot, frame, q, v = arm
    frame_id = TaskSpace(robot, frame, ["x", "y", "z"]).frame_id
    position = _frame_reference(robot, frame_id, q, v)[0]
    plant = PinocchioPlant(robot, frame_id, _contact_models(position)["linear_spring"])
    tau, h = np.full(robot.nq, 0.5), 1e-3

    def f(q_k, v_k):
        return plant.acceleration(q_k, v_k, tau).copy()

    a1 = f(q, v)
    q2, v2 = q + 0.5 * h * v, v + 0.5 * h * a1
    a2 = f(q2, v2)
    q3, v3 = q + 0.5 * h * v2, v + 0.5 * h * a2
    a3 = f(q3, v3)
    q4, v4 = q + h * v3, v + h * a3
    a4 = f(q4, v4)
    q_expected = q + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4)
    v_expected = v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    q_next, v_next = plant.step(q, v, tau, h)
    # The kernel does the same float operations in the same order: equal to the last bit.
    np.testing.assert_array_equal(q_next, q_expected)
    np.testing.assert_array_equal(v_next, v_expected)
    q_reused, v_reused = plant.step(q, v, tau, h, plant.contact_state(q, v))
    np.testing.assert_array_equal(q_reused, q_expected)
    np.testing.assert_array_equal(v_reused, v_expected)
    # Fresh arrays each step, never the plant's buffers.
    q_again, _ = plant.step(q, v, tau, h)
    assert not np.shares_memory(q_again, q_next)


def test_contact_state_is_of_its_own_state_after_the_plant_moved_on(two_link, two_link_task):
    """Copies, and a Jacobian deferred to its first read that is still the one at (q, v)."""
    wall = Plane(np.array([0.61, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0]))
    plant = PinocchioPlant(two_link, two_link_task.frame_id, LinearSpring(wall, 1e4))
    q, v = np.array([-0.78694, 1.57387]), np.array([0.2, -0.1])
    state = plant.contact_state(q, v)
    kept = [state.position_world.copy(), state.velocity_world.copy(), state.rotation_world.copy()]
    plant.step(q, v, np.zeros(2), 1e-3)
    later = plant.contact_state(q + 0.3, v)
    expected = _frame_reference(two_link, two_link_task.frame_id, q, v)[3]
    np.testing.assert_allclose(state.jacobian_linear, expected, rtol=0, atol=1e-14)
    assert state.jacobian_linear is state.jacobian_linear  # computed once
    assert not np.allclose(later.jacobian_linear, expected)
    for array, before in zip(
        (state.position_world, state.velocity_world, state.rotation_world), kept, strict=True
    ):
        np.testing.assert_array_equal(array, before)
