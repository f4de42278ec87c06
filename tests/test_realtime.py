"""Real-time hygiene of ``compute_torque``: after the first calls, nothing accumulates.

What is asserted: over 500 calls after 500 calls of warm-up, the memory traced by
``tracemalloc`` that is still held when the calls return (Python objects and NumPy array
buffers) grows by less than 8 kB in all, i.e. by less than 17 bytes per call. A call that
left one array behind (a growing history, a cache that fills) would keep at least ~100
bytes per call, 50 kB here; the tolerance is for the interpreter's own small-object
bookkeeping. Temporaries that a call allocates and frees again are NOT asserted on (NumPy
expressions allocate them): the test measures the largest, and the docs' dated speed measurements (docs/developer/speed_history.md)
reports it.
"""

from __future__ import annotations

import gc
import tracemalloc

import numpy as np
import pytest

from afsmc_pin.experiments import load_config
from afsmc_pin.experiments.config import DEFAULT_CONFIG
from afsmc_pin.experiments.runs.build import build_experiment

CALLS = 500
TOLERANCE_BYTES = 8192


def retained_and_transient_bytes(controller, q, v, wrench, period, calls=CALLS):
    """Net traced bytes kept by ``calls`` calls, and the largest temporary of one call.

    Tracing starts with ``calls`` calls of warm-up (tracemalloc's own first-time records,
    lazy caches), then the growth over the next ``calls`` calls is measured.
    """
    controller.reset()  # t starts again at 0: a new clock of the calls
    tracemalloc.start()
    try:
        for k in range(calls):
            controller.compute_torque(k * period, q, v, wrench)
        gc.collect()
        before = tracemalloc.get_traced_memory()[0]
        transient = 0
        for k in range(calls, 2 * calls):
            tracemalloc.reset_peak()
            start = tracemalloc.get_traced_memory()[0]
            controller.compute_torque(k * period, q, v, wrench)
            transient = max(transient, tracemalloc.get_traced_memory()[1] - start)
        gc.collect()
        retained = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
    return retained, transient


@pytest.mark.parametrize(
    "controller_type", ["afsmc", "smc1", "smc2", "ideal", "hybrid_pid", "impedance"]
)
def test_compute_torque_keeps_no_memory_across_calls(controller_type):
    config, base_dir = load_config(DEFAULT_CONFIG, [f"controller.type={controller_type}"])
    experiment = build_experiment(config, base_dir)
    q, v = experiment.q0, experiment.v0 + 1e-3
    wrench = np.array([5.0, 0.0, 0.0])
    # Two windows: a one-off allocation elsewhere in the process (a warnings registry entry,
    # a cache of another module) can fall into one of them; a per-call leak is in both.
    windows = [
        retained_and_transient_bytes(
            experiment.controller, q, v, wrench, experiment.controller.period
        )
        for _ in range(2)
    ]
    retained = min(window[0] for window in windows)
    assert min(window[1] for window in windows) > 0  # the measurement sees the call's work
    assert retained < TOLERANCE_BYTES, f"{retained} bytes kept after {CALLS} calls"


def _median_transient_bytes(call, calls=600):
    """Median over ``calls`` of the traced bytes a call allocates and frees again."""
    for _ in range(50):
        call()
    sizes = []
    tracemalloc.start()
    try:
        for _ in range(calls):
            tracemalloc.reset_peak()
            start = tracemalloc.get_traced_memory()[0]
            call()
            sizes.append(tracemalloc.get_traced_memory()[1] - start)
    finally:
        tracemalloc.stop()
    return float(np.median(sizes))


@pytest.mark.parametrize(
    "path", [DEFAULT_CONFIG, "configs/arms/panda_table_circle.yaml"], ids=["nominal", "panda"]
)
def test_afsmc_step_calls_no_numpy(path):
    """AFSMC's step works in its own buffers: besides its Pinocchio calls and its one
    compiled kernel it calls no NumPy function (so creates no array), and it returns the
    same torque buffer every call. (Pinocchio's bindings return copies of data.J and of the
    frame placement; numba's dispatch keeps per-argument bookkeeping: neither is ours.)"""
    import sys

    loaded, base_dir = load_config(path, [])
    experiment = build_experiment(loaded, base_dir)
    controller = experiment.controller
    q, v, wrench = experiment.q0, experiment.v0 + 1e-3, np.array([0.0, 0.0, 5.0])
    tau = controller.compute_torque(0.0, q, v, wrench)
    calls: set[str] = set()

    def record(frame, event, arg):
        if event == "c_call":
            calls.add(f"{getattr(arg, '__module__', None)}.{arg.__name__}")
        elif event == "call":
            calls.add(f"{frame.f_code.co_filename.rpartition('/')[2]}:{frame.f_code.co_name}")

    sys.setprofile(record)
    try:
        result = controller.compute_torque(controller.period, q, v, wrench)
    finally:
        sys.setprofile(None)
    assert result is tau
    assert not {call for call in calls if "numpy" in call}, calls
    allowed = {
        "sys.setprofile",
        "controller.py:compute_torque",  # the boundary, then the step's Python part
        "afsmc.py:afsmc_step",  # one compiled call: checks, stages, steps
        "robot_state.py:update",
        "reference_grid.py:row",
        "builtins.round",
        "builtins.abs",
        "builtins.max",
    }
    ours = {call for call in calls if "pinocchio" not in call and "numba" not in call}
    assert ours <= allowed, ours


CONTROLLER_TYPES = ["afsmc", "smc1", "smc2", "ideal", "hybrid_pid", "impedance"]


def _controller(controller_type, *overrides):
    config, base_dir = load_config(
        DEFAULT_CONFIG, [f"controller.type={controller_type}", *overrides]
    )
    experiment = build_experiment(config, base_dir)
    return experiment, experiment.controller


@pytest.mark.parametrize("controller_type", CONTROLLER_TYPES)
def test_controller_buffers_are_one_workspace_of_its_own(controller_type):
    """Every float buffer of a built-in controller is a part of its own workspace; the
    diagnostics are NumPy views of it (the same views every call), compact at its start;
    reset() brings the step's results back bit for bit."""
    experiment, controller = _controller(controller_type)
    _, other = _controller(controller_type)
    assert not np.shares_memory(controller.workspace, other.workspace)
    q, v = experiment.q0, experiment.v0 + 1e-3
    wrench = np.array([5.0, 0.0, 0.0])
    period = controller.period
    first = [controller.compute_torque(k * period, q, v, wrench).copy() for k in range(5)]
    tau = controller.compute_torque(5 * period, q, v, wrench)
    assert np.shares_memory(tau, controller.workspace)
    diagnostics = controller.diagnostics()
    assert diagnostics
    for name, view in diagnostics.items():
        assert view.base is controller.workspace, name
        assert controller.diagnostics()[name] is view, name
    start = controller.workspace.__array_interface__["data"][0]
    ends = [
        view.__array_interface__["data"][0] - start + view.itemsize
        + sum((size - 1) * stride for size, stride in zip(view.shape, view.strides, strict=True))
        for view in diagnostics.values()
    ]  # fmt: skip
    assert max(ends) <= 0.1 * controller.workspace.nbytes  # the signals come first
    controller.reset()
    again = [controller.compute_torque(k * period, q, v, wrench).copy() for k in range(5)]
    np.testing.assert_array_equal(np.array(again), np.array(first))
