"""MuJoCo's native contact at a stiffness given in N/m: press the paper's arm on its wall.

The MuJoCo plant's ``contact: native`` derives ``solref``/``solimp`` from the configured
stiffness k [N/m] and damping c [N·s/m] (``afsmc_pin.simulation.mujoco_model.native_solref``).
This script holds the 2-link arm against the wall with gravity compensation plus a known push
F along the wall normal, lets the contact settle, and prints the measured force (from
``mj_contactForce``), the penetration and the static stiffness F/δ against k.

    python examples/mujoco_stiffness_two_link.py
"""

from __future__ import annotations

import argparse

import numpy as np
import pinocchio as pin

from afsmc_pin.contacts import KelvinVoigt, Plane
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.robot import RobotModel
from afsmc_pin.simulation import MujocoOptions, MujocoPlant

STEP = 2e-4


def press(stiffness: float, push: float, settle: float) -> tuple[float, float]:
    """Measured normal force [N] and penetration [m] after ``settle`` seconds of pushing."""
    robot = RobotModel.from_urdf(PROJECT_ROOT / "urdf" / "two_link_planar.urdf")
    wall = Plane(np.array([0.61, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0]))
    # Damping near critical for the arm's ~7 kg effective mass, so the contact settles.
    damping = 1.8 * np.sqrt(stiffness * 7.0)
    plant = MujocoPlant(
        robot,
        robot.frame_id("tool"),
        KelvinVoigt(wall, stiffness, damping),
        MujocoOptions(contact="native"),
        STEP,
    )
    data = robot.model.createData()
    q, v = np.array([-0.78694, 1.57387]), np.zeros(2)
    for _ in range(int(round(settle / STEP))):
        state = plant.contact_state(q, v)
        tau = pin.computeGeneralizedGravity(robot.model, data, q)
        tau = tau + state.jacobian_linear.T @ np.array([push, 0.0, 0.0])
        q, v = plant.step(q, v, tau, STEP, state)
    state = plant.contact_state(q, v)
    return float(state.contact.force_on_environment[0]), state.contact.penetration


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--settle", type=float, default=1.0, help="settling time [s]")
    parser.add_argument("--stiffness", type=float, nargs="+", default=[1e3, 1e4, 1e5])
    parser.add_argument("--push", type=float, nargs="+", default=[5.0, 20.0])
    args = parser.parse_args()
    print("| k [N/m] | push [N] | measured F [N] | penetration [mm] | F/δ / k − 1 [%] |")
    print("| --- | --- | --- | --- | --- |")
    for stiffness in args.stiffness:
        for push in args.push:
            force, penetration = press(stiffness, push, args.settle)
            error = (force / penetration / stiffness - 1.0) * 100.0
            print(f"| {stiffness:g} | {push:g} | {force:.4f} | {penetration * 1e3:.4f} | "
                  f"{error:+.3f} |")  # fmt: skip


if __name__ == "__main__":
    main()
