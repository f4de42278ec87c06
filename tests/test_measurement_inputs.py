"""The boundary of ``compute_torque``: what a driver hands a controller is checked once.

Every wrong input is a one-line ``MeasurementError`` (a ``ValueError``) that leaves the
controller's state, and the memory around every one of its buffers, unchanged; every
float array or sequence of numbers is converted without a compile.
"""

from __future__ import annotations

import sys
import warnings

import numba
import numpy as np
import pytest

from afsmc_pin import workspace
from afsmc_pin.exceptions import MeasurementError
from afsmc_pin.experiments import load_config
from afsmc_pin.experiments.config import DEFAULT_CONFIG
from afsmc_pin.experiments.runs.build import build_experiment

CONTROLLERS = ["afsmc", "smc1", "smc2", "ideal", "hybrid_pid", "impedance"]
GUARD = 64
SENTINEL = 1234.5678


@pytest.fixture
def guarded_buffers(monkeypatch):
    """Every controller buffer allocated inside a band of SENTINEL; returns the whole arrays."""
    arrays = []

    def guarded(size):
        whole = np.full(size + 2 * GUARD, SENTINEL)
        arrays.append(whole)
        inside = whole[GUARD : GUARD + size]
        inside[:] = 0.0
        return inside

    original = workspace.new_workspace
    for module in list(sys.modules.values()):
        if getattr(module, "new_workspace", None) is original:
            monkeypatch.setattr(module, "new_workspace", guarded)
    return arrays


def build(controller_type, overrides=()):
    config, base_dir = load_config(
        DEFAULT_CONFIG, [f"controller.type={controller_type}", *overrides]
    )
    return build_experiment(config, base_dir)


def wrong_inputs(n):
    """(argument, value) pairs that must be refused, for an n-joint arm."""
    good = np.full(n, 0.1)
    strings = np.array(["a"] * n)
    return [
        ("measured_wrench", np.zeros(2)),
        ("measured_wrench", np.zeros(9)),
        ("measured_wrench", np.arange(12.0)),
        ("measured_wrench", np.ones(200)),
        ("measured_wrench", np.array([0.0, np.nan, 1.0])),
        ("measured_wrench", np.zeros((2, 3))),
        ("measured_wrench", np.zeros(3, dtype=np.int32)),
        ("measured_wrench", "0 0 1"),
        ("measured_wrench", None),
        ("q", np.zeros(n + 1)),
        ("q", np.append(good[:-1], np.inf)),
        ("q", np.zeros(n, dtype=np.int32)),
        ("q", np.zeros(n, dtype=complex)),
        ("q", strings),
        ("v", np.zeros(n - 1)),
        ("v", [0.0] * (n - 1) + [float("nan")]),
        ("t", float("nan")),
        ("t", "0.1"),
    ]


@pytest.mark.parametrize("controller_type", CONTROLLERS)
def test_wrong_inputs_are_one_line_errors_that_write_nothing(controller_type, guarded_buffers):
    experiment = build(controller_type)
    controller = experiment.controller
    n = controller.robot.nq
    q, v, wrench = experiment.q0, np.full(n, 0.01), np.array([3.0, 0.0, 0.0])
    for k in range(5):  # a controller with state to lose
        controller.compute_torque(k * controller.period, q, v, wrench)
    assert guarded_buffers, "the controller's buffers were not allocated by new_workspace"
    before = [array.copy() for array in guarded_buffers]
    for name, value in wrong_inputs(n):
        arguments = {"t": 5 * controller.period, "q": q, "v": v, "measured_wrench": wrench}
        arguments[name] = value
        with pytest.raises(ValueError) as raised:
            controller.compute_torque(**arguments)
        assert isinstance(raised.value, MeasurementError)
        message = str(raised.value)
        assert "\n" not in message and f" {name}" in message, message
        for whole, saved in zip(guarded_buffers, before, strict=True):
            np.testing.assert_array_equal(whole, saved, err_msg=f"{name} = {value!r} wrote")


def test_errors_name_what_was_received_and_what_is_expected():
    controller = build("afsmc").controller
    q = np.zeros(2)
    cases = {
        "compute_torque: measured_wrench has shape (9,); expected (3,) force [N] or (6,) "
        "wrench (force [N], torque [N·m])": (q, q, np.zeros(9)),
        "compute_torque: q has shape (3,); expected (2,), one value per joint in the order "
        "joint1, joint2": (np.zeros(3), q, np.zeros(3)),
        "compute_torque: v[1] is nan; expected finite values": (q, [0.0, np.nan], np.zeros(3)),
        "compute_torque: q has dtype int32; expected floats (an array of any float dtype, or "
        "a sequence of numbers)": (q.astype(np.int32), q, np.zeros(3)),
    }
    for expected, (q_, v_, wrench_) in cases.items():
        with pytest.raises(MeasurementError) as raised:
            controller.compute_torque(0.0, q_, v_, wrench_)
        assert str(raised.value) == expected


def _step_kernel_signatures():
    """How many machine-code versions every kernel of the package holds."""
    counts = {}
    for name, module in list(sys.modules.items()):
        if not name.startswith("afsmc_pin."):
            continue
        for attribute, value in vars(module).items():
            if isinstance(value, numba.core.registry.CPUDispatcher):
                counts[f"{name}.{attribute}"] = len(value.signatures)
    return counts


@pytest.mark.parametrize("controller_type", CONTROLLERS)
def test_any_float_array_or_list_gives_the_float64_torque_without_a_compile(controller_type):
    experiment = build(controller_type)
    controller = experiment.controller
    n = controller.robot.nq
    q, v = experiment.q0 + 0.01, np.linspace(-0.1, 0.1, n)
    wrench = np.array([4.0, -0.5, 0.2])
    controller.reset()
    expected = controller.compute_torque(0.0, q, v, wrench).copy()
    read_only = q.copy()
    read_only.flags.writeable = False
    strided = np.repeat(v, 2)[::2]
    variants = [
        (q.tolist(), v.tolist(), wrench.tolist()),
        (read_only, strided, wrench.astype(">f8")),
        (q, v, np.concatenate([wrench, [0.3, -0.2, 0.1]])),  # a wrench: its torque is unused
        (tuple(q), v, np.asfortranarray(wrench)),
    ]
    counts = _step_kernel_signatures()
    for q_, v_, wrench_ in variants:
        controller.reset()
        tau = controller.compute_torque(0.0, q_, v_, wrench_)
        np.testing.assert_array_equal(tau, expected)
    controller.reset()
    tau32 = controller.compute_torque(0.0, q.astype(np.float32), v, wrench)
    np.testing.assert_allclose(tau32, expected, rtol=1e-5, atol=1e-5 * np.abs(expected).max())
    assert _step_kernel_signatures() == counts  # nothing compiled, nothing loaded


def test_a_call_spacing_off_the_period_warns_once():
    controller = build("afsmc").controller
    q, v, wrench = np.array([-0.78694, 1.57387]), np.zeros(2), np.zeros(3)
    period = controller.period
    rng = np.random.default_rng(0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # 10 % jitter around the period: no warning
        for k in range(300):
            controller.compute_torque((k + rng.uniform(-0.1, 0.1)) * period, q, v, wrench)
    controller.reset()
    with pytest.warns(RuntimeWarning, match="calls are 0.0004 s apart.*period is 0.0002 s"):
        for k in range(300):
            controller.compute_torque(2 * k * period, q, v, wrench)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # once
        for k in range(300, 600):
            controller.compute_torque(2 * k * period, q, v, wrench)


def test_a_refused_call_does_not_count_in_the_clock():
    controller = build("afsmc").controller
    q, v = np.array([-0.78694, 1.57387]), np.zeros(2)
    clock = controller.inputs.clock.copy()
    with pytest.raises(MeasurementError):
        controller.compute_torque(0.0, q, v, np.zeros(4))
    np.testing.assert_array_equal(controller.inputs.clock, clock)


@pytest.mark.parametrize("controller_type", CONTROLLERS)
def test_every_law_checks_in_its_step_kernel_one_compiled_call(controller_type):
    """On fixed surfaces without a sensor adapter, a call is the law's one step kernel
    alone, its checks inside: no separate ``stage_inputs``, no second kernel."""
    experiment = build(controller_type)
    controller = experiment.controller
    q, v, wrench = experiment.q0, np.full(controller.robot.nq, 0.01), np.array([3.0, 0.0, 0.0])
    controller.compute_torque(0.0, q, v, wrench)
    kernels = []

    def record(frame, event, arg):
        if event == "call" and "/afsmc_pin/" in frame.f_code.co_filename:
            kernels.append(frame.f_code.co_name)

    sys.setprofile(record)
    try:
        controller.compute_torque(controller.period, q, v, wrench)
    finally:
        sys.setprofile(None)
    compiled = [name for name in kernels if name.endswith("_step") or name == "stage_inputs"]
    step = {"afsmc": "afsmc_step", "hybrid_pid": "hybrid_step", "impedance": "impedance_step"}
    assert compiled == [step.get(controller_type, "ideal_step")], kernels
    np.testing.assert_array_equal(controller.inputs.q, q)
