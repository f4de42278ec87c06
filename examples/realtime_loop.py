"""A 1 kHz wall-clock loop around the controller, with the robot in another process.

Run: ``python examples/realtime_loop.py [--duration 6] [--config PANDA_CONFIG]``.

The *robot* is a separate process, as a driver's robot is: MuJoCo (the project's MuJoCo
model of the config's URDF, ``simulation/mujoco_model.py``) against the true table of the
config's ``environment``, on its own clock. Every millisecond it sends (k, t, q, q̇, the
6-D force/torque reading of a sensor at ``panda_link8``, in that sensor's axes and the
robot's sign, with a tare and the hand's weight in it) over a UNIX datagram socket, and
applies the τ it gets back; a τ that has not arrived 0.8 ms after its state was sent is a
*deadline miss* (the robot holds the previous τ, as a torque-callback driver would).

The *controller* is this process: ``afsmc_pin.load_controller`` builds it from the config's
controller sections alone, at the start pose the robot reports, with the sensor described
in ``sensing.force_sensor``; ``warm_up`` loads its kernels before the first tick. The loop
receives a state, calls ``compute_torque``, sends τ. Printed: deadline misses, p50 / p99 /
max of ``compute_torque`` (wall clock, and the CPU time this thread spent in it: the
difference is time spent waiting for a core), of the controller's whole cycle (receive →
compute → send) and of the robot's round trip (send → τ back), and the task (force and
line tracking over the last second, with the truth the robot process measures).
"""

from __future__ import annotations

import argparse
import gc
import multiprocessing
import socket
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PANDA = ROOT / "configs" / "arms" / "example_robot_data" / "panda.yaml"
#: The controller's beliefs: a controller config states them (an experiment would default
#: them to its true environment); here the table of the Panda config.
BELIEFS = [
    "estimates.stiffness=1.0e4",
    "estimates.surface={type: plane, point: [0.18259, -0.027103, 0.552951], "
    "normal: [0.0646, 0.114, 0.9914]}",
]
#: The wrist sensor: at the flange, reading the hand (0.73 kg + two 15 g fingers) and a tare.
SENSOR = {
    "frame": "panda_link8",
    "convention": "on_robot",
    "bias": [1.2, -0.8, 2.5, 0.03, -0.05, 0.01],
    "tool": {"mass": 0.76, "com": [-0.0067, 0.0071, 0.0315]},
}
#: A τ later than this after its state was sent misses its deadline [s of a 1 ms period].
DEADLINE_FRACTION = 0.8
#: Bytes of one datagram: at most 64 float64.
PACKET = 64 * 8
STOP = -1.0


def _robot_process(config_path: str, duration: float, connection: socket.socket, results) -> None:
    """The robot: MuJoCo on its own 1 kHz clock; sends states, applies the τ it gets."""
    from afsmc_pin.contacts.friction import build_contact_model
    from afsmc_pin.controllers.force_sensor import ForceSensor
    from afsmc_pin.controllers.sensing import ForceSensorOptions
    from afsmc_pin.experiments.config import load_config
    from afsmc_pin.experiments.runs.build import initial_state, load_robot
    from afsmc_pin.geometry.surface import SURFACES
    from afsmc_pin.registry import build_plugin
    from afsmc_pin.robot.task_space import TaskSpace
    from afsmc_pin.simulation.mujoco_plant import MujocoPlant

    config, base_dir = load_config(config_path)
    robot = load_robot(config.robot, base_dir)
    task = TaskSpace.at_configuration(
        robot, config.robot.frame_name, config.robot.task_axes, np.array(config.initial.q)
    )
    surface = build_plugin(SURFACES, config.environment.surface, "environment.surface")
    contact_model = build_contact_model(config.environment.contact, "environment.contact", surface)
    plant = MujocoPlant.from_options(robot, task.frame_id, contact_model, config.simulation)
    q, v = initial_state(config, robot, task)
    period = 1e-3
    substeps = int(round(period / config.simulation.step))
    sensor = ForceSensor(robot, task.frame_id, ForceSensorOptions(**SENSOR), period)
    n = robot.nq
    connection.send(np.concatenate([[0.0], q]).tobytes())  # hello: the start pose
    connection.recv(PACKET)  # the controller is warm
    ticks = int(round(duration / period))
    tau = np.zeros(n)
    round_trips, missed = np.full(ticks, np.nan), 0
    log = np.zeros((ticks, 7))  # t, F along the normal, position (3), penetration, in contact
    clock = time.perf_counter
    start = clock() + 0.01
    for k in range(ticks):
        tick = start + k * period
        while clock() < tick - 5e-5:  # sleep to the tick (spinning would take a core)
            time.sleep(max(tick - clock() - 5e-5, 0.0) * 0.5)
        while clock() < tick:
            pass
        contact = plant.contact_state(q, v)
        reading = sensor.reading(q, contact.contact.force_on_environment)
        sent = clock()
        connection.send(np.concatenate([[k, k * period], q, v, reading]).tobytes())
        deadline = sent + DEADLINE_FRACTION * period
        while True:  # τ of this state, or a miss
            remaining = deadline - clock()
            if remaining <= 0:
                missed += 1
                break
            connection.settimeout(remaining)
            try:
                packet = np.frombuffer(connection.recv(PACKET))
            except TimeoutError:
                missed += 1
                break
            if packet[0] == k:
                tau = packet[1:].copy()
                round_trips[k] = (clock() - sent) * 1e6
                break
        force = contact.contact.force_on_environment
        log[k] = (k * period, float(-surface.normal @ force), *contact.position_world,
                  contact.contact.penetration, contact.contact.in_contact)  # fmt: skip
        for substep in range(substeps):
            q, v = plant.step(q, v, tau, period / substeps, contact if substep == 0 else None)
    connection.send(np.array([STOP]).tobytes())
    results.put({"missed": missed, "round_trips": round_trips, "log": log})


def _percentiles(samples: np.ndarray) -> str:
    p50, p99, peak = np.nanpercentile(samples, [50, 99, 100])
    return f"{p50:.1f} / {p99:.1f} / {peak:.1f}"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=str(PANDA), help="a shipped Panda config")
    parser.add_argument("--duration", type=float, default=6.0, help="wall-clock time [s]")
    args = parser.parse_args()
    from afsmc_pin import load_controller

    ours, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_DGRAM)
    context = multiprocessing.get_context("spawn")
    results = context.Queue()
    robot = context.Process(
        target=_robot_process, args=(args.config, args.duration, theirs, results), daemon=True
    )
    robot.start()
    q0 = np.frombuffer(ours.recv(PACKET))[1:]
    overrides = [*BELIEFS, "controller.period=0.001", f"sensing.force_sensor={SENSOR}"]
    setup = load_controller(args.config, overrides, q0=q0)  # warms up
    controller, n = setup.controller, len(setup.joints.names)
    effort = setup.joints.effort
    ours.send(b"ready")
    ticks = int(round(args.duration / setup.period))
    torque_us, cycle_us = np.full(ticks, np.nan), np.full(ticks, np.nan)
    torque_cpu_us = np.full(ticks, np.nan)
    cpu_clock = time.thread_time
    clock = time.perf_counter
    gc.disable()  # the loop allocates little; no collection pauses inside it
    try:
        while True:
            packet = np.frombuffer(ours.recv(PACKET))
            received = clock()
            if packet[0] == STOP:
                break
            k, t = int(packet[0]), packet[1]
            q, v, reading = packet[2 : 2 + n], packet[2 + n : 2 + 2 * n], packet[2 + 2 * n :]
            start, cpu_start = clock(), cpu_clock()
            tau = controller.compute_torque(t, q, v, reading)
            done, cpu_done = clock(), cpu_clock()
            command = np.clip(tau, -effort, effort)  # the driver's limits, not the law's
            ours.send(np.concatenate([[k], command]).tobytes())
            torque_us[k], cycle_us[k] = (done - start) * 1e6, (clock() - received) * 1e6
            torque_cpu_us[k] = (cpu_done - cpu_start) * 1e6
    finally:
        gc.enable()
    robot_results = results.get(timeout=30)
    robot.join(timeout=30)
    log = robot_results["log"]
    desired = np.array([setup.references.position.sample(t).value[:3] for t in log[:, 0]])
    print(f"{ticks} ticks at {1 / setup.period:.0f} Hz wall clock, {args.duration:g} s")
    print(f"deadline misses: {robot_results['missed']} of {ticks}")
    print("| [µs] | p50 / p99 / max |")
    print("| --- | --- |")
    print(f"| compute_torque | {_percentiles(torque_us)} |")
    print(f"| compute_torque, CPU time of this thread | {_percentiles(torque_cpu_us)} |")
    print(f"| controller cycle (receive → compute → send) | {_percentiles(cycle_us)} |")
    round_trips = _percentiles(robot_results["round_trips"])
    print(f"| robot round trip (state sent → τ back) | {round_trips} |")
    return _report_task(setup, log, desired, args.duration)


def _report_task(setup, log: np.ndarray, desired: np.ndarray, duration: float) -> int:
    """The task over the last second (the project's default criteria): met (0) or missed (3)."""
    if duration < 3.0:
        print("task: not judged (a run shorter than 3 s)")
        return 0
    window = log[:, 0] >= duration - 1.0
    final_force = float(setup.references.force.sample(duration).value[0])
    tolerance = max(0.05 * abs(final_force), 0.5)
    force_error = float(np.abs(log[window, 1] - final_force).max())
    normal = setup.environment.surface.normal_at(log[-1, 2:5])
    offset = log[window, 2:5] - desired[window]
    tangential = offset - np.outer(offset @ normal, normal)
    position_error = float(np.linalg.norm(tangential, axis=1).max())
    met = force_error <= tolerance and position_error <= 0.01 and bool(log[window, 6].all())
    print(
        f"task: {'met' if met else 'missed'}: |F - F_d| <= {force_error:.3f} N over the last "
        f"second (tolerance {tolerance:g} N), tangential error <= {position_error * 1e3:.3f} mm "
        "(tolerance 10 mm)"
    )
    return 0 if met else 3


if __name__ == "__main__":
    sys.exit(main())
