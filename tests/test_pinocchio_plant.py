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
    HuntCrossley,
    KelvinVoigt,
    LinearSpring,
    Plane,
    Sphere,
    UnilateralContact,
)
from afsmc_pin.robot import RobotModel, TaskSpace
from afsmc_pin.robot.joint_friction import apply_joint_dynamics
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


class QuadraticPush(UnilateralContact):
    """A user plugin that gives only the normal law, F_n = k δ² + c δ̇ (clipped by the base)."""

    def __init__(self, surface, stiffness, damping):
        super().__init__(surface)
        self.stiffness, self.damping = stiffness, damping

    @classmethod
    def from_params(cls, params, **context):
        raise NotImplementedError("built directly in tests")

    def normal_force(self, penetration, penetration_rate):
        return self.stiffness * penetration**2 + self.damping * penetration_rate


@pytest.fixture(scope="module", params=["panda", "kinova"])
def arm(request):
    """(robot, frame name, q, v): the Panda (n = 7) and the Kinova (3 continuous joints)."""
    rng = np.random.default_rng(7)
    if request.param == "panda":
        robot = RobotModel.from_example_robot_data("panda")
        # Its URDF's 0.003 N·m·s/rad damping would take the friction step (its own tests).
        apply_joint_dynamics(robot, viscous=0.0)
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


def _built_in_laws(plane):
    """Every built-in normal law on ``plane``, bare and with friction."""
    friction = FrictionParams(coulomb=0.3, viscous=2.0, regularization_velocity=1e-3)
    laws = {
        "linear_spring": LinearSpring(plane, 1e4),
        "bilateral_linear_spring": LinearSpring(plane, 1e4, unilateral=False),
        "kelvin_voigt": KelvinVoigt(plane, 1e4, 300.0),
        "hunt_crossley": HuntCrossley(plane, 1e6, 1e7, 1.5),
    }
    for name in ("kelvin_voigt", "hunt_crossley", "linear_spring"):
        laws[f"{name}_friction"] = FrictionalContact(laws[name], friction)
    return laws


@pytest.mark.parametrize(
    "law",
    [
        "linear_spring",
        "bilateral_linear_spring",
        "kelvin_voigt",
        "hunt_crossley",
        "kelvin_voigt_friction",
        "hunt_crossley_friction",
        "linear_spring_friction",
    ],
)
@pytest.mark.parametrize(
    ("depth", "approach"), [(1e-3, 1.0), (1e-3, -1.0), (-1e-3, 1.0)], ids=["in", "out", "free"]
)
def test_compiled_stage_law_is_the_python_contact_force(arm, law, depth, approach):
    """The stage kernel's F̄, δ and contact flag equal ``contact_force``'s, and so does q̈.

    The plane lies ``depth`` below the contact point, its normal tilted off the frame's
    velocity, so the point moves into it (``approach`` 1) or out of it (−1) while sliding:
    every branch (clipping, no pull, friction) is reached across the cases.
    """
    robot, frame, q, v = arm
    frame_id = TaskSpace(robot, frame, ["x", "y", "z"]).frame_id
    position, _, velocity, jacobian = _frame_reference(robot, frame_id, q, v)
    direction = -approach * velocity / np.linalg.norm(velocity) + np.array([0.3, -0.2, 0.1])
    normal = direction / np.linalg.norm(direction)
    plane = Plane(position + depth * normal, normal)
    contact_model = _built_in_laws(plane)[law]
    expected = contact_model.contact_force(position, velocity)
    plant = PinocchioPlant(robot, frame_id, contact_model)
    assert plant.compiled_contact
    measured = plant.contact_state(q, v).contact
    scale = max(1.0, float(np.max(np.abs(expected.force_on_environment))))
    np.testing.assert_allclose(
        measured.force_on_environment, expected.force_on_environment, rtol=0, atol=1e-12 * scale
    )
    assert measured.penetration == pytest.approx(expected.penetration, rel=0, abs=1e-15)
    assert measured.in_contact == expected.in_contact
    tau = np.random.default_rng(2).uniform(-5.0, 5.0, robot.nq)
    reference = pin.aba(
        robot.model,
        robot.model.createData(),
        robot.configuration(q),
        v,
        tau - jacobian.T @ expected.force_on_environment,
    )
    accelerations = plant.acceleration(q, v, tau)
    atol = 1e-12 * np.max(np.abs(reference))
    np.testing.assert_allclose(accelerations, reference, rtol=0, atol=atol)


def test_the_in_contact_case_reaches_friction_and_the_withdrawing_one_clips(arm):
    """The cases above are not vacuous: friction adds a tangential force, withdrawal clips."""
    robot, frame, q, v = arm
    frame_id = TaskSpace(robot, frame, ["x", "y", "z"]).frame_id
    position, _, velocity, _ = _frame_reference(robot, frame_id, q, v)
    speed = np.linalg.norm(velocity)
    for approach, expect_contact in ((1.0, True), (-1.0, False)):
        direction = -approach * velocity / speed + np.array([0.3, -0.2, 0.1])
        normal = direction / np.linalg.norm(direction)
        laws = _built_in_laws(Plane(position + 1e-3 * normal, normal))
        plant = PinocchioPlant(robot, frame_id, laws["kelvin_voigt_friction"])
        contact = plant.contact_state(q, v).contact
        assert contact.in_contact is expect_contact
        if expect_contact:  # a tangential part: F̄ is not along n̂
            force = contact.force_on_environment
            assert np.linalg.norm(force - (force @ normal) * normal) > 1.0


def test_a_user_plugin_law_runs_through_its_contact_force_with_friction(arm):
    """A plugin has no compiled law: the plant calls it (and friction on it) in Python."""
    robot, frame, q, v = arm
    frame_id = TaskSpace(robot, frame, ["x", "y", "z"]).frame_id
    position, _, velocity, jacobian = _frame_reference(robot, frame_id, q, v)
    table = Plane(position, np.array([0.0, 0.0, 1.0]))
    friction = FrictionParams(coulomb=0.3, viscous=2.0, regularization_velocity=1e-3)
    push = np.array([3.0, -2.0, -7.0])  # into the table: F_n = 7 N
    contact_model = FrictionalContact(ConstantPush(table, push), friction)
    plant = PinocchioPlant(robot, frame_id, contact_model)
    assert not plant.compiled_contact
    tangential = velocity - velocity[2] * np.array([0.0, 0.0, 1.0])
    speed = np.linalg.norm(tangential)
    gain = 0.3 * 7.0 * np.tanh(speed / 1e-3) / speed + 2.0
    expected = push + gain * tangential
    measured = plant.contact_state(q, v).contact
    np.testing.assert_allclose(measured.force_on_environment, expected, rtol=1e-12)
    tau = np.zeros(robot.nq)
    reference = pin.aba(
        robot.model,
        robot.model.createData(),
        robot.configuration(q),
        v,
        tau - jacobian.T @ expected,
    )
    atol = 1e-12 * np.max(np.abs(reference))
    np.testing.assert_allclose(plant.acceleration(q, v, tau), reference, rtol=0, atol=atol)


def test_a_replaced_contact_model_takes_effect(two_link, two_link_task):
    """Setting ``plant.contact_model`` (an environment event) re-binds the stage kernel."""
    wall = Plane(np.array([0.61, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0]))
    plant = PinocchioPlant(two_link, two_link_task.frame_id, LinearSpring(wall, 1e4))
    q, v = np.array([-0.78, 1.57]), np.zeros(2)
    first = plant.contact_state(q, v).contact
    assert first.in_contact and plant.compiled_contact
    plant.contact_model = LinearSpring(wall, 2e4)
    np.testing.assert_allclose(
        plant.contact_state(q, v).contact.force_on_environment, 2.0 * first.force_on_environment
    )
    plant.contact_model = ConstantPush(wall, [1.0, 2.0, 3.0])
    assert not plant.compiled_contact
    np.testing.assert_array_equal(plant.contact_state(q, v).contact.force_on_environment, [1, 2, 3])
    plant.contact_model = LinearSpring(wall, 1e4)
    assert plant.compiled_contact
    np.testing.assert_array_equal(
        plant.contact_state(q, v).contact.force_on_environment, first.force_on_environment
    )


@pytest.mark.parametrize("approach", [1.0, -1.0], ids=["in", "out"])
def test_a_user_plugin_normal_law_is_clipped_like_the_built_in_ones(arm, approach):
    """A ``UnilateralContact`` plugin with only ``normal_force``: the plant runs it in Python."""
    robot, frame, q, v = arm
    frame_id = TaskSpace(robot, frame, ["x", "y", "z"]).frame_id
    position, _, velocity, _ = _frame_reference(robot, frame_id, q, v)
    direction = -approach * velocity / np.linalg.norm(velocity) + np.array([0.3, -0.2, 0.1])
    normal = direction / np.linalg.norm(direction)
    contact_model = QuadraticPush(Plane(position + 1e-2 * normal, normal), 1e6, 1e4)
    plant = PinocchioPlant(robot, frame_id, contact_model)
    assert not plant.compiled_contact
    rate = -float(normal @ velocity)
    magnitude = max(1e6 * 1e-4 + 1e4 * rate, 0.0)
    assert (magnitude > 0.0) == (approach > 0.0)  # pushing in, clipped while withdrawing
    measured = plant.contact_state(q, v).contact
    np.testing.assert_allclose(measured.force_on_environment, -magnitude * normal, atol=1e-9)
    assert measured.in_contact == (magnitude > 0.0)
    assert measured.penetration == pytest.approx(1e-2, abs=1e-15)


@pytest.mark.parametrize("law", ["linear_spring", "kelvin_voigt_friction_on_a_ball", "user_plugin"])
def test_a_contact_state_frame_holds_its_kinematics_and_contact_row_by_row(arm, law):
    """The one array the simulator logs and guards: x, ẋ, R, F̄, (δ, in contact, 0)."""
    from afsmc_pin.simulation.plant import FORCE, POSITION, ROTATION, STATUS, VELOCITY, ContactState

    robot, frame, q, v = arm
    frame_id = TaskSpace(robot, frame, ["x", "y", "z"]).frame_id
    position = _frame_reference(robot, frame_id, q, v)[0]
    model = _contact_models(position)[law]
    state = PinocchioPlant(robot, frame_id, model).contact_state(q, v)
    rows = state.frame
    np.testing.assert_array_equal(rows[POSITION], state.position_world)
    np.testing.assert_array_equal(rows[VELOCITY], state.velocity_world)
    np.testing.assert_array_equal(rows[ROTATION], state.rotation_world)
    np.testing.assert_array_equal(rows[FORCE], state.contact.force_on_environment)
    assert rows[STATUS, 0] == state.contact.penetration
    assert rows[STATUS, 1] == (1.0 if state.contact.in_contact else 0.0)
    # The public constructor (another plant's) packs the same frame.
    packed = ContactState(
        state.position_world, state.velocity_world, state.jacobian_linear, state.contact,
        state.rotation_world,
    )  # fmt: skip
    np.testing.assert_array_equal(packed.frame[:STATUS], rows[:STATUS])
    np.testing.assert_array_equal(packed.frame[STATUS, :2], rows[STATUS, :2])
    assert packed.jacobian_linear is state.jacobian_linear


def test_a_measured_contact_state_is_reused_whatever_was_evaluated_since(arm):
    """ABA's f_ext is reused only while it is still the state's: interleaved states agree."""
    robot, frame, q, v = arm
    frame_id = TaskSpace(robot, frame, ["x", "y", "z"]).frame_id
    position = _frame_reference(robot, frame_id, q, v)[0]
    plant = PinocchioPlant(robot, frame_id, _contact_models(position)["linear_spring"])
    tau = np.full(robot.nq, 0.5)
    q_other, v_other = q + 0.01, -v
    expected = plant.acceleration(q, v, tau).copy()
    expected_other = plant.acceleration(q_other, v_other, tau).copy()
    first = plant.contact_state(q, v)
    other = plant.contact_state(q_other, v_other)
    for state, (q_k, v_k, a_k) in [
        (first, (q, v, expected)),
        (other, (q_other, v_other, expected_other)),
        (other, (q_other, v_other, expected_other)),
        (first, (q, v, expected)),
    ]:
        np.testing.assert_array_equal(plant.acceleration(q_k, v_k, tau, state), a_k)
    plant.acceleration(q_other, v_other, tau)  # a stage in between
    np.testing.assert_array_equal(plant.acceleration(q, v, tau, first), expected)
