"""What the simulation loop itself costs per control step, beside the controller and the plant.

Run: ``python benchmarks/loop_overhead.py [CONFIG ...] [--duration 1] [--repeats 7]``
(default: the paper's nominal config and the Panda table config). Two measurements per
config, each the median (and the minimum) of ``--repeats`` runs of ``--duration`` simulated
seconds, after one warm-up run (which loads the compiled kernels):

- *instrumented*: a real run; its wall time minus the time spent inside
  ``compute_torque``, ``plant.step`` and ``plant.contact_state`` (each call timed with
  ``perf_counter``, the clock's own cost subtracted), per control step. What is left is the
  loop: events, guards, noise, saturation, the log row, ``controller.diagnostics()``,
  the contact monitor, and the log's derived fields and references after the run.
- *stub*: the same loop with a controller and a plant that return fixed values captured at
  q0 (``compute_torque`` a fixed τ, ``diagnostics()`` a fixed dict of the real controller's
  signals, ``contact_state`` a fixed state, ``step`` the same (q, q̇)); with
  ``--free-references`` the references return fixed samples too, leaving the loop's own work.

The machine may be shared: compare versions run alternately, and quote medians.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from typing import Any

from afsmc_pin.experiments import load_config
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.simulation.simulator import Simulator

CONFIGS = ("configs/paper/nominal.yaml", "configs/arms/panda_table_circle.yaml")


def _timed(call: Callable[..., Any], spent: list[float]) -> Callable[..., Any]:
    clock = time.perf_counter

    def wrapper(*args: Any, **kwargs: Any) -> Any:
        start = clock()
        result = call(*args, **kwargs)
        spent[0] += clock() - start
        return result

    return wrapper


def _clock_cost() -> float:
    clock, calls = time.perf_counter, 100_000
    start = clock()
    for _ in range(calls):
        clock()
        clock()
    return (clock() - start) / calls


def instrumented(path: str, duration: float, repeats: int) -> list[float]:
    """Loop time per control step [µs] of real runs, the controller's and plant's removed."""
    config, base = load_config(path, [f"simulation.duration={duration}"])
    experiment = build_experiment(config, base)
    simulator, controller, plant = experiment.simulator, experiment.controller, experiment.plant
    spent, clock_cost = [0.0], _clock_cost()
    controller.compute_torque = _timed(controller.compute_torque, spent)
    plant.step = _timed(plant.step, spent)
    plant.contact_state = _timed(plant.contact_state, spent)
    samples = []
    for repeat in range(repeats + 1):
        controller.reset()
        spent[0] = 0.0
        start = time.perf_counter()
        result = simulator.run(experiment.q0, experiment.v0)
        wall = time.perf_counter() - start
        rows = len(result.arrays["t"])
        calls = 2 * rows + (rows - 1) * simulator.substeps
        if repeat:  # the first run loads the compiled kernels
            samples.append((wall - spent[0] - calls * clock_cost) / rows * 1e6)
    return samples


def stubbed(path: str, duration: float, repeats: int, free_references: bool) -> list[float]:
    """Time per control step [µs] of the loop around a fixed controller and plant."""
    config, base = load_config(path, [f"simulation.duration={duration}"])
    experiment = build_experiment(config, base)
    controller, plant, q, v = (
        experiment.controller, experiment.plant, experiment.q0, experiment.v0
    )  # fmt: skip
    contact = plant.contact_state(q, v)
    tau = controller.compute_torque(0.0, q, v, contact.contact.force_on_environment)
    diagnostics = controller.diagnostics()
    controller.compute_torque = lambda *args: tau
    controller.diagnostics = lambda: diagnostics
    plant.contact_state = lambda q, v: contact
    plant.step = lambda q, v, tau, h, contact=None: (q, v)
    if free_references:
        for reference in experiment.references:
            fixed = reference.sample(0.0)
            reference.sample = lambda t, fixed=fixed: fixed
    simulator = Simulator(
        plant, controller, experiment.references, experiment.task, config.simulation
    )
    samples = []
    for repeat in range(repeats + 1):
        start = time.perf_counter()
        result = simulator.run(q, v)
        if repeat:
            samples.append((time.perf_counter() - start) / len(result.arrays["t"]) * 1e6)
    return samples


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("configs", nargs="*", default=list(CONFIGS))
    parser.add_argument("--duration", type=float, default=1.0, help="simulated time [s]")
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    columns = ("loop of a real run", "stub loop", "stub loop, free references")
    print("| config | " + " | ".join(f"{name} [µs/step]" for name in columns) + " |")
    print("| --- | --- | --- | --- |")
    for path in args.configs:
        cells = [
            instrumented(path, args.duration, args.repeats),
            stubbed(path, args.duration, args.repeats, free_references=False),
            stubbed(path, args.duration, args.repeats, free_references=True),
        ]
        text = " | ".join(f"{statistics.median(s):.1f} (min {min(s):.1f})" for s in cells)
        print(f"| {path} | {text} |", flush=True)


if __name__ == "__main__":
    main()
