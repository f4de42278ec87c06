"""What the boundary's checks cost, piece by piece: the floor of a separate compiled call.

``compute_torque`` checks (t, q, q̇, wrench) in one compiled call (``stage_inputs``) before
the Pinocchio calls and the step kernel. Issue 20 asks the checks to cost ≤ 0.5 µs. This
measures, in one process with samples of every row taken in turn (the machine may be busy:
compare rows, not runs), what that budget is made of:

- numba's dispatch of a kernel that does nothing, with 1, 3, 5 and 10 float64 array
  arguments (C-contiguous; and 5 arguments typed any-layout read-only, as ``stage_inputs``
  is);
- ``stage_inputs`` itself on a 7-joint buffer, and ``MeasurementInputs.accept`` around it;
- a Python type gate (class, dtype and stride of three arrays), the cheapest check that
  could keep a wrong type from reaching a lazily compiled kernel if the checks moved into
  the step kernel's own dispatch;
- an empty Python call, the timer's and the loop's own cost, which every row includes;
- where the checks are now: AFSMC's step kernel on the Panda (``afsmc_step``) with its
  checks off (on checked inputs) and on (the caller's arrays), and ``compute_torque``
  against ``control_step`` on checked inputs (what ``afsmc-pin bench`` calls a checked and
  an unchecked call).

    python benchmarks/boundary_floor.py [--samples 3000] [--calls 10]

Prints a markdown table of medians [µs per call].
"""

from __future__ import annotations

import argparse
import os
import time
import warnings
from collections.abc import Callable

import numba
import numpy as np
from numba import types

from afsmc_pin.controllers.measurement.measurement_inputs import MeasurementInputs, stage_inputs

PANDA = "configs/arms/example_robot_data/panda.yaml"
ANY = types.Array(types.float64, 1, "A", readonly=True)
C = types.float64[::1]


@numba.njit(types.int64(C), cache=False)
def _one(a):
    return 0


@numba.njit(types.int64(C, C, C), cache=False)
def _three(a, b, c):
    return 0


@numba.njit(types.int64(types.float64, C, C, C, C), cache=False)
def _five(t, a, b, c, d):
    return 0


@numba.njit(types.int64(types.float64, ANY, ANY, ANY, C), cache=False)
def _five_any(t, a, b, c, d):
    return 0


@numba.njit(types.int64(C, C, C, C, C, C, C, C, C, C), cache=False)
def _ten(a, b, c, d, e, f, g, h, i, j):
    return 0


FLOAT64 = np.dtype(np.float64)


def _type_gate(q: np.ndarray, v: np.ndarray, w: np.ndarray) -> bool:
    ndarray = np.ndarray
    return (
        q.__class__ is ndarray and v.__class__ is ndarray and w.__class__ is ndarray
        and q.dtype is FLOAT64 and v.dtype is FLOAT64 and w.dtype is FLOAT64
        and q.strides[0] == 8 and v.strides[0] == 8 and w.strides[0] == 8
    )  # fmt: skip


def rows(n: int = 7) -> dict[str, Callable[[], object]]:
    """The calls measured, by name."""
    q, v, w = np.zeros(n), np.zeros(n), np.zeros(6)
    inputs = MeasurementInputs([f"joint{i}" for i in range(n)], 1e-3)
    buffer = inputs.buffer
    clock = iter(range(10**12))
    return {
        "empty Python call": lambda: None,
        "numba call, 1 array": lambda: _one(q),
        "numba call, 3 arrays": lambda: _three(q, v, w),
        "numba call, t + 4 arrays": lambda: _five(0.5, q, v, w, buffer),
        "numba call, t + 4 arrays (3 any-layout read-only)": (
            lambda: _five_any(0.5, q, v, w, buffer)
        ),
        "numba call, 10 arrays": lambda: _ten(q, v, w, q, v, w, q, v, w, buffer),
        "stage_inputs (checks and copies, n = 7)": (
            lambda: stage_inputs(next(clock) * 1e-3, q, v, w, buffer)
        ),
        "MeasurementInputs.accept (n = 7)": lambda: inputs.accept(next(clock) * 1e-3, q, v, w),
        "Python type gate, 3 arrays": lambda: _type_gate(q, v, w),
        **_panda_rows(clock),
    }


def _panda_rows(clock) -> dict[str, Callable[[], object]]:
    """AFSMC's step kernel on the Panda, its checks off and on, and the calls around it."""
    from afsmc_pin.controllers.sliding_mode.afsmc import afsmc_step
    from afsmc_pin.experiments import load_config
    from afsmc_pin.experiments.runs.build import build_experiment

    # the rows share one clock of t: the calls' spacing is off the period (warned once)
    warnings.filterwarnings("ignore", "compute_torque: the calls are", RuntimeWarning)
    config, base_dir = load_config(PANDA, [])
    experiment = build_experiment(config, base_dir)
    controller = experiment.controller
    controller.warm_up()
    q, v, wrench = experiment.q0, np.zeros(controller.robot.nq), np.array([0.0, 0.0, 5.0])
    inputs, period = controller.inputs, controller.period
    controller.compute_torque(0.0, q, v, wrench)  # stages the inputs the unchecked rows read
    staged_q, staged_v, force = inputs.q.copy(), inputs.v.copy(), inputs.force.copy()
    step_arrays = controller._step_arrays
    row = controller.references.row(0.0)
    return {
        "AFSMC step kernel, checks off (Panda, n = 7)": lambda: afsmc_step(
            next(clock) * period, staged_q, staged_v, force, row, False, *step_arrays
        ),
        "AFSMC step kernel, checks on (Panda)": lambda: afsmc_step(
            next(clock) * period, q, v, wrench, row, True, *step_arrays
        ),
        "control_step, checked inputs (Panda)": lambda: controller.control_step(
            next(clock) * period, staged_q, staged_v, force, None
        ),
        "compute_torque (Panda)": lambda: controller.compute_torque(
            next(clock) * period, q, v, wrench
        ),
    }


def measure(samples: int, calls: int) -> dict[str, float]:
    """Median µs per call of each row; a sample is ``calls`` calls, rows sampled in turn."""
    calls_by_name = rows()
    for call in calls_by_name.values():
        call()  # compiled (no cache) before timing
    times: dict[str, list[float]] = {name: [] for name in calls_by_name}
    clock = time.perf_counter
    for _ in range(samples):
        for name, call in calls_by_name.items():
            start = clock()
            for _ in range(calls):
                call()
            times[name].append((clock() - start) / calls)
    return {name: float(np.median(values)) * 1e6 for name, values in times.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=3000)
    parser.add_argument("--calls", type=int, default=10)
    args = parser.parse_args()
    load = os.getloadavg()[0]
    medians = measure(args.samples, args.calls)
    empty = medians["empty Python call"]
    print("| call | median [µs] | less the empty call [µs] |")
    print("| --- | --- | --- |")
    for name, value in medians.items():
        print(f"| {name} | {value:.3f} | {value - empty:.3f} |")
    print()
    print(f"load average {load:.1f} at the start; numba {numba.__version__}")


if __name__ == "__main__":
    main()
