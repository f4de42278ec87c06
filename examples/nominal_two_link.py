"""The paper's nominal experiment built in code: robot, wall, AFSMC, simulator, plot.

Run: ``python examples/nominal_two_link.py [--duration 10] [--out nominal_two_link.png]``
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from afsmc_pin.contacts import LinearSpring, Plane
from afsmc_pin.controllers import (
    AFSMC,
    AFSMCParams,
    ControllerContext,
    EnvironmentEstimate,
    SensingOptions,
)
from afsmc_pin.references import Constant, Exponential, ReferenceSet
from afsmc_pin.robot import RobotModel, TaskSpace, estimated_robot, solve_position_ik
from afsmc_pin.simulation import PinocchioPlant, SimulationOptions, Simulator

URDF = Path(__file__).resolve().parents[1] / "urdf" / "two_link_planar.urdf"


def main(duration: float, out: Path) -> None:
    # The true arm (Table 1) and its task space: x1 = world x, x2 = world z.
    robot = RobotModel.from_urdf(URDF)
    task = TaskSpace(robot, "tool", ["x", "z"])
    # The wall at x1e = 0.61 m, k = 1e4 N/m (eq. 3), pushing only.
    wall = Plane(point=np.array([0.61, 0.0, 0.0]), normal=np.array([-1.0, 0.0, 0.0]))
    environment = LinearSpring(wall, stiffness=1e4)

    # The controller's own beliefs: a copy of the model (lengths could be scaled) and k̂.
    model = estimated_robot(robot, link_length_scale=1.0)
    model_task = TaskSpace(model, "tool", ["x", "z"])
    q0 = solve_position_ik(robot, task, np.array([0.61, 0.0]), np.array([-0.787, 1.574]))
    references = ReferenceSet(
        force=Constant(np.array([20.0])),
        position=Exponential(np.array([0.61, 0.0]), np.array([0.61, 0.5]), time_constant=1.0),
        posture=Constant(q0),
    )
    period = 2e-4
    context = ControllerContext(
        model, model_task, EnvironmentEstimate(wall, 1e4), references, period, SensingOptions()
    )
    controller = AFSMC(context, AFSMCParams(period=period))  # Table 2 defaults

    simulator = Simulator(
        PinocchioPlant(robot, task.frame_id, environment),
        controller,
        references,
        task,
        SimulationOptions(duration=duration, step=2e-4),
    )
    result = simulator.run(q0, np.zeros(2))
    log = result.arrays
    print(
        f"{result.status}: F(end) = {log['F'][-1, 0]:.4f} N, "
        f"x2(end) - x2_d(end) = {log['x'][-1, 1] - log['x_d'][-1, 1]:.2e} m"
    )

    figure, (force_axis, position_axis) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    force_axis.plot(log["t"], log["F"][:, 0], label="F")
    force_axis.plot(log["t"], log["F_d"][:, 0], "--", label="F_d")
    force_axis.set_ylabel("F [N]")
    force_axis.legend()
    position_axis.plot(log["t"], log["x"][:, 1], label="x2")
    position_axis.plot(log["t"], log["x_d"][:, 1], "--", label="x2_d")
    position_axis.set_ylabel("x2 [m]")
    position_axis.set_xlabel("t [s]")
    position_axis.legend()
    figure.tight_layout()
    figure.savefig(out, dpi=110)
    print(f"plot written to {out}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--duration", type=float, default=10.0, help="simulated time [s]")
    parser.add_argument("--out", type=Path, default=Path("nominal_two_link.png"))
    arguments = parser.parse_args()
    main(arguments.duration, arguments.out)
