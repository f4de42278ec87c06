"""The Pinocchio plant's implicit Coulomb/stiction step: exact stick, exact slide, both plants.

On the paper's 2-link arm without gravity, joint 1 pushed by a constant torque, joint 2 by
none: while joint 2 sticks (its friction holds the reaction), the arm is one rigid body about
joint 1 of inertia M_11 (constant), so q_1(t) = ½ (τ − F_c)/M_11 t² once it slides.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import minimize

from afsmc_pin.contacts import LinearSpring, Plane
from afsmc_pin.robot import RobotModel, RobotState, TaskSpace
from afsmc_pin.robot.joint_friction import apply_joint_dynamics
from afsmc_pin.simulation import PinocchioPlant
from afsmc_pin.simulation.joint_friction_step import dry_friction_torque

ROOT = Path(__file__).resolve().parents[1]
Q0 = np.array([0.3, 0.5])
STEP = 2e-4


def far_plane() -> LinearSpring:
    """A contact that never touches (the arm moves in free space)."""
    return LinearSpring(Plane(point=np.array([100.0, 0, 0]), normal=np.array([-1.0, 0, 0])), 1e4)


def two_link(plant_class=PinocchioPlant, integrator="rk4", **dynamics):
    robot = RobotModel.from_urdf(ROOT / "urdf" / "two_link_planar.urdf", gravity=np.zeros(3))
    apply_joint_dynamics(robot, **dynamics)
    frame = robot.frame_id("tool")
    if plant_class is PinocchioPlant:
        return PinocchioPlant(robot, frame, far_plane(), integrator)
    return plant_class(robot, frame, far_plane(), step=STEP)


def push(plant, tau1, duration=1.0, v0=(0.0, 0.0)):
    q, v = Q0.copy(), np.array(v0, dtype=float)
    tau = np.array([tau1, 0.0])
    for _ in range(int(round(duration / STEP))):
        q, v = plant.step(q, v, tau, STEP)
    return q, v


def inertia_about_joint1(robot) -> float:
    task = TaskSpace.at_configuration(robot, "tool", ["x", "y"], Q0)
    return float(RobotState(robot, task, Q0, np.zeros(2)).M[0, 0])


def random_problem(rng, n):
    root = rng.normal(size=(n, n))
    A = root @ root.T + 0.05 * np.eye(n)
    return A, rng.normal(size=n), rng.uniform(0.0, 1.0, n) * (rng.uniform(size=n) > 0.2)


@pytest.mark.parametrize("seed", range(20))
def test_the_friction_torque_solves_the_box_qp(seed):
    """f minimises ½ fᵀAf − fᵀv over |f| ≤ F, and v⁺ = v − Af meets the friction cone (1)."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 8))
    A, v_free, bound = random_problem(rng, n)
    torque, state = np.zeros(n), np.zeros(n)
    passes = dry_friction_torque(A, v_free, bound, torque, state, np.zeros((n, n + 3)),
                                 np.zeros(n, dtype=np.int64))  # fmt: skip
    assert passes <= 4 * n + 4  # the active-set method settled by itself
    reference = minimize(
        lambda f: 0.5 * f @ A @ f - f @ v_free, np.zeros(n), jac=lambda f: A @ f - v_free,
        bounds=list(zip(-bound, bound, strict=True)), method="L-BFGS-B",
        options={"ftol": 1e-15, "gtol": 1e-12},
    )  # fmt: skip
    np.testing.assert_allclose(torque, reference.x, atol=1e-5)
    v_end = v_free - A @ torque
    assert np.all(np.abs(torque) <= bound + 1e-12)
    sticking = state == 0
    np.testing.assert_allclose(v_end[sticking], 0.0, atol=1e-12)
    rubbing = bound > 0  # a joint without friction is at its (zero) bound, whatever v⁺
    assert np.all(v_end[(state == 1) & rubbing] >= -1e-12)
    assert np.all(v_end[(state == -1) & rubbing] <= 1e-12)
    np.testing.assert_array_equal(torque[state != 0], (state * bound)[state != 0])


@pytest.mark.parametrize("integrator", ["rk4", "semi_implicit_euler"])
def test_below_breakaway_nothing_moves_above_it_slides_at_the_coulomb_level(integrator):
    plant = two_link(integrator=integrator, coulomb=1.0, static=1.2)
    q, v = push(plant, 0.99 * 1.2)
    np.testing.assert_array_equal(v, 0.0)
    assert np.max(np.abs(q - Q0)) < 1e-12
    q, v = push(plant, 1.21)  # breaks away at 1.2, then slides against 1.0
    acceleration = 0.21 / inertia_about_joint1(plant.robot)
    np.testing.assert_allclose(v[0], acceleration, rtol=2e-3)
    np.testing.assert_allclose(q[0] - Q0[0], 0.5 * acceleration, rtol=2e-3)
    assert v[1] == 0.0 and abs(q[1] - Q0[1]) < 1e-9  # joint 2 sticks throughout


def test_stiction_a_sliding_joint_keeps_sliding_between_the_two_levels():
    """F_c < τ < F_s: from rest it sticks, already sliding it accelerates at (τ − F_c)/M_11."""
    plant = two_link(coulomb=1.0, static=1.5)
    _, v = push(plant, 1.3, duration=0.5)
    np.testing.assert_array_equal(v, 0.0)
    _, v = push(plant, 1.3, duration=0.5, v0=(0.01, 0.0))
    np.testing.assert_allclose(
        v[0], 0.01 + 0.5 * 0.3 / inertia_about_joint1(plant.robot), rtol=2e-3
    )


def test_a_sliding_joint_stops_and_sticks_when_its_friction_can_hold_it():
    """No torque, v0 > 0: v decays at F_c/M_11 to 0 (within one step), then stays at 0."""
    plant = two_link(coulomb=1.0)
    M_11 = inertia_about_joint1(plant.robot)
    stop = 0.05 * M_11 / 1.0
    _, v = push(plant, 0.0, duration=0.5 * stop, v0=(0.05, 0.0))
    np.testing.assert_allclose(v[0], 0.025, rtol=1e-3)
    _, v = push(plant, 0.0, duration=stop + 0.1, v0=(0.05, 0.0))
    np.testing.assert_array_equal(v, 0.0)


def test_viscous_friction_decays_the_velocity_stably_at_any_rate():
    """Joint 2 held by stiction, joint 1 with viscous b only: q̇_1 = q̇_0 e^(−b t / M_11).

    The viscous torque is linearly implicit, b v⁺ held over the step: exactly the geometric
    decay (1 + h b/M_11)⁻ᵏ, within h b²t/(2 M_11²) of the exponential, and stable where
    explicit RK4 (h b/M_11 < 2.78) is not.
    """
    for viscous, steps in ((3.0, 5000), (2e5, 10)):  # h b / M_11 ≈ 5·10⁻⁵ and 3.7
        plant = two_link(coulomb=[0.0, 1e6], viscous=[viscous, 0.0])
        M_11 = inertia_about_joint1(plant.robot)
        _, v = push(plant, 0.0, duration=steps * STEP, v0=(0.2, 0.0))
        np.testing.assert_allclose(v[0], 0.2 * (1 + STEP * viscous / M_11) ** -steps, rtol=1e-9)
        assert v[1] == 0.0
    plant = two_link(coulomb=[0.0, 50.0], viscous=[3.0, 0.0])
    _, v = push(plant, 0.0, duration=1.0, v0=(0.2, 0.0))
    M_11 = inertia_about_joint1(plant.robot)
    np.testing.assert_allclose(v[0], 0.2 * np.exp(-3.0 / M_11), rtol=STEP * 9.0 / M_11**2)


def test_armature_makes_the_joint_heavier():
    plant = two_link(coulomb=1.0, armature=[0.4, 0.0])
    _, v = push(plant, 2.0)
    np.testing.assert_allclose(v[0], 1.0 / inertia_about_joint1(plant.robot), rtol=2e-3)
    assert inertia_about_joint1(plant.robot) == pytest.approx(
        inertia_about_joint1(two_link().robot) + 0.4
    )


def test_pinocchio_and_mujoco_agree_below_and_above_breakaway():
    """A joint pushed at 95 % and 105 % of its friction: the two plants within 2 %.

    1 N·m Coulomb friction, 0.1 N·m·s/rad viscous, 0.1 kg·m² armature on both joints; 1 s
    at 0.2 ms. Above breakaway the displacements agree to 2 % of each other; below it each
    plant's creep is under 2 % of the displacement above it.
    """
    pytest.importorskip("mujoco")
    from afsmc_pin.simulation.mujoco_plant import MujocoPlant

    dynamics = {"coulomb": 1.0, "viscous": 0.1, "armature": 0.1}
    results = {}
    for plant_class in (PinocchioPlant, MujocoPlant):
        plant = two_link(plant_class, **dynamics)
        results[plant_class.__name__] = [push(plant, tau)[0] - Q0 for tau in (0.95, 1.05)]
    (pin_below, pin_above), (mj_below, mj_above) = results.values()
    assert pin_above[0] > 1e-3
    np.testing.assert_allclose(mj_above[0], pin_above[0], rtol=0.02)
    assert abs(pin_below[0]) <= 0.02 * pin_above[0]
    assert abs(mj_below[0]) <= 0.02 * pin_above[0]
