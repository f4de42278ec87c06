"""Stick accuracy of joint friction in both plants: push a joint below and above breakaway.

The paper's 2-link arm without gravity, both joints with Coulomb friction F_c, viscous
friction b and armature I_a: joint 1 is pushed by a constant torque τ from rest for 1 s at
the plant step h, joint 2 by nothing (its friction holds it: the arm turns as one body about
joint 1, of inertia M_11). Exactly, the joint stays at rest for τ ≤ F_s and otherwise moves
by Δq = ½ (τ − F_c)/M_11 t² (for b = 0; with b, the exponential solution). The script prints
Δq of the Pinocchio plant (implicit friction step), of the MuJoCo plant (``frictionloss``,
``solimpfriction`` impedance 0.9999) and the exact one, and the creep a regularised Coulomb
law F_c tanh(q̇/v_s) would have at the smallest v_s explicit RK4 can integrate at h on a
joint of inertia I_a (a wrist whose link is light beside its rotor).

    python examples/joint_friction_two_link.py [--step 2e-4]
"""

from __future__ import annotations

import argparse

import numpy as np

from afsmc_pin.contacts import LinearSpring, Plane
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.robot import RobotModel, RobotState, TaskSpace
from afsmc_pin.robot.joint_friction import apply_joint_dynamics
from afsmc_pin.simulation import PinocchioPlant

Q0 = np.array([0.3, 0.5])
#: explicit RK4 is stable for h·rate < 2.78 on a real pole
RK4_LIMIT = 2.78


def robot(coulomb: float, static: float, viscous: float, armature: float) -> RobotModel:
    path = PROJECT_ROOT / "urdf" / "two_link_planar.urdf"
    model = RobotModel.from_urdf(path, gravity=np.zeros(3))
    apply_joint_dynamics(model, coulomb=coulomb, static=static, viscous=viscous, armature=armature)
    return model


def plant(kind: str, model: RobotModel, step: float):
    free_space = LinearSpring(Plane(np.array([100.0, 0, 0]), np.array([-1.0, 0, 0])), 1e4)
    if kind == "pinocchio":
        return PinocchioPlant(model, model.frame_id("tool"), free_space)
    from afsmc_pin.simulation.mujoco_plant import MujocoPlant

    return MujocoPlant(model, model.frame_id("tool"), free_space, step=step)


def push(target, tau1: float, step: float, duration: float = 1.0) -> float:
    q, v = Q0.copy(), np.zeros(2)
    tau = np.array([tau1, 0.0])
    for _ in range(int(round(duration / step))):
        q, v = target.step(q, v, tau, step)
    return float(q[0] - Q0[0])


def exact(tau1: float, coulomb: float, static: float, viscous: float, inertia: float) -> float:
    """Δq_1 after 1 s: 0 below breakaway, else I q̈ = τ − F_c − b q̇ from rest."""
    if tau1 <= static:
        return 0.0
    drive = tau1 - coulomb
    if viscous == 0.0:
        return 0.5 * drive / inertia
    rate = viscous / inertia
    return drive / viscous * (1.0 - (1.0 - np.exp(-rate)) / rate)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step", type=float, default=2e-4, help="plant step h [s]")
    args = parser.parse_args()
    coulomb, viscous, armature = 1.0, 0.1, 0.1
    rows = []
    for static in (coulomb, 1.2 * coulomb):
        model = robot(coulomb, static, viscous, armature)
        task = TaskSpace.at_configuration(model, "tool", ["x", "y"], Q0)
        inertia = float(RobotState(model, task, Q0, np.zeros(2)).M[0, 0])
        kinds = ["pinocchio"] + (["mujoco"] if static == coulomb else [])
        for ratio in (0.5, 0.95, 0.99, 1.01, 1.05, 2.0):
            tau1 = ratio * static
            moved = {kind: push(plant(kind, model, args.step), tau1, args.step) for kind in kinds}
            rows.append((static, tau1, exact(tau1, coulomb, static, viscous, inertia), moved))
    units = f"F_c = {coulomb} N·m, b = {viscous} N·m·s/rad, I_a = {armature} kg·m²"
    print(f"{units}, h = {args.step} s (Δq after 1 s)")
    print("| F_s [N·m] | τ [N·m] | exact Δq [rad] | Pinocchio Δq [rad] | MuJoCo Δq [rad] |")
    print("| --- | --- | --- | --- | --- |")
    for static, tau1, reference, moved in rows:
        mujoco = f"{moved['mujoco']:.6g}" if "mujoco" in moved else "(no stiction)"
        pinocchio = f"{moved['pinocchio']:.6g}"
        print(f"| {static:g} | {tau1:.4g} | {reference:.6g} | {pinocchio} | {mujoco} |")
    smallest = coulomb * args.step / (RK4_LIMIT * armature)
    print(
        f"A regularised law F_c tanh(q̇/v_s) on a joint of inertia {armature:g} kg·m² needs "
        f"v_s ≥ F_c h / (2.78 I) = {smallest:.3g} rad/s for explicit RK4 at h; pushed at "
        f"0.95 F_c it creeps at v_s artanh(0.95) = {smallest * np.arctanh(0.95):.3g} rad/s."
    )


if __name__ == "__main__":
    main()
