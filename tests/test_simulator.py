"""The simulation loop: free-motion energy, zero-order hold, contact loss, guards, determinism."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import run_nominal

from afsmc_pin.contacts import LinearSpring, Plane
from afsmc_pin.controllers import Controller, ControllerContext, EnvironmentEstimate, SensingOptions
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments import load_config, run_experiment
from afsmc_pin.experiments.config import DEFAULT_CONFIG
from afsmc_pin.references import Constant, ReferenceSet
from afsmc_pin.simulation import PinocchioPlant, SimulationOptions, Simulator

FAR_WALL = Plane(np.array([5.0, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0]))
WALL = Plane(np.array([0.61, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0]))
Q0 = np.array([-0.78694, 1.57387])


class ScriptedTorque(Controller):
    """Test controller: τ = torque_of(t), counts its calls."""

    def __init__(self, context, torque_of):
        super().__init__(context)
        self.torque_of = torque_of
        self.calls = []

    @classmethod
    def from_params(cls, params, **context):
        raise NotImplementedError("built directly in tests")

    def control_step(self, t, q, v, force_world, measured_task=None):
        self.calls.append(t)
        return np.asarray(self.torque_of(t, q, v), dtype=float)

    def reset(self):
        super().reset()
        self.calls = []

    def diagnostics(self):
        return {}


def make_simulator(robot, task, surface, torque_of, period=1e-3, **options):
    references = ReferenceSet(Constant(np.zeros(1)), Constant(np.zeros(2)), Constant(Q0))
    context = ControllerContext(
        robot, task, EnvironmentEstimate(surface, 1e4), references, period, SensingOptions()
    )
    controller = ScriptedTorque(context, torque_of)
    plant = PinocchioPlant(robot, task.frame_id, LinearSpring(surface, 1e4))
    options.setdefault("step", 2e-4)
    simulator = Simulator(plant, controller, references, task, SimulationOptions(**options))
    return simulator, controller


def total_energy(robot, q, v):
    data = robot.model.createData()
    kinetic = pin.computeKineticEnergy(robot.model, data, q, v)
    potential = pin.computePotentialEnergy(robot.model, data, q)
    return kinetic + potential


def test_free_motion_conserves_energy_with_rk4(two_link, two_link_task):
    simulator, _ = make_simulator(
        two_link, two_link_task, FAR_WALL, lambda t, q, v: np.zeros(2), duration=1.0,
        joint_limits="warn",  # the free swing passes the URDF's ±π range
    )  # fmt: skip
    result = simulator.run(np.array([0.3, 0.5]), np.zeros(2))
    assert result.status == "completed"
    energies = [
        total_energy(two_link, q, v)
        for q, v in zip(result.arrays["q"], result.arrays["v"], strict=True)
    ]
    drift = np.max(np.abs(np.array(energies) - energies[0]))
    assert drift < 1e-6 * abs(energies[0])
    assert np.ptp(result.arrays["q"][:, 0]) > 0.5  # the arm really swung


def test_controller_runs_at_its_period_with_zero_order_hold(two_link, two_link_task):
    simulator, controller = make_simulator(
        two_link, two_link_task, FAR_WALL, lambda t, q, v: np.array([np.sin(50 * t), 0.0]),
        period=1e-3, duration=0.1,
    )  # fmt: skip
    result = simulator.run(Q0, np.zeros(2))
    assert simulator.substeps == 5
    np.testing.assert_allclose(controller.calls, np.arange(101) * 1e-3, atol=1e-12)
    assert result.arrays["t"].shape == (101,)
    np.testing.assert_allclose(result.arrays["tau"][:, 0], np.sin(50 * result.arrays["t"]))


def test_period_must_be_a_whole_multiple_of_the_step(two_link, two_link_task):
    with pytest.raises(ConfigError, match="controller.period: 0.0005 s must be a whole multiple"):
        make_simulator(two_link, two_link_task, WALL, lambda t, q, v: np.zeros(2),
                       period=5e-4, step=2e-4)  # fmt: skip


def push_then_pull(t, q, v):
    """Push into the wall for 0.2 s, then pull away."""
    return np.array([60.0, 0.0]) if t < 0.2 else np.array([-120.0, 0.0])


@pytest.mark.parametrize(
    ("policy", "status"), [("stop", "contact_lost"), ("continue", "completed")]
)
def test_contact_loss_is_detected_and_handled(two_link, two_link_task, policy, status):
    data = two_link.model.createData()

    def gravity_hold(t, q, v):
        return push_then_pull(t, q, v) + pin.computeGeneralizedGravity(two_link.model, data, q)

    simulator, _ = make_simulator(
        two_link, two_link_task, WALL, gravity_hold, duration=0.6, on_contact_loss=policy
    )
    result = simulator.run(Q0, np.zeros(2))
    assert result.status == status
    assert result.contact_loss_time is not None and 0.2 < result.contact_loss_time < 0.4
    in_contact = result.arrays["in_contact"]
    assert in_contact[(result.arrays["t"] > 0.05) & (result.arrays["t"] < 0.2)].all()
    if policy == "stop":
        assert result.arrays["t"][-1] < 0.5
        assert "contact lost at t =" in result.message
    else:
        assert result.arrays["t"][-1] == pytest.approx(0.6)


def test_same_config_and_seed_give_the_same_log():
    overrides = ["simulation.duration=0.3", "sensing.force_noise_std=0.5", "seed=11"]
    first, second = run_nominal(overrides), run_nominal(overrides)
    for key, array in first.arrays.items():
        np.testing.assert_array_equal(array, second.arrays[key], err_msg=key)
    other = run_nominal([*overrides[:-1], "seed=12"])
    assert not np.array_equal(first.arrays["tau"], other.arrays["tau"])


def test_semi_implicit_euler_agrees_with_rk4_on_the_nominal_force():
    rk4 = run_nominal(["simulation.duration=1.0"])
    euler = run_nominal(["simulation.duration=1.0", "simulation.integrator=semi_implicit_euler"])
    np.testing.assert_allclose(euler.arrays["F"][-1], rk4.arrays["F"][-1], rtol=0.02)


def test_a_live_viewer_gets_each_logged_row_and_the_log_is_unchanged():
    overrides = ["simulation.duration=0.05", "sensing.force_noise_std=0.5"]
    rows = []
    config, base_dir = load_config(DEFAULT_CONFIG, overrides)
    watched = run_experiment(config, base_dir, plots=False, on_step=lambda row: rows.append(row))
    plain = run_nominal(overrides)
    assert len(rows) == len(plain.arrays["t"]) == 251
    for key, array in plain.arrays.items():
        np.testing.assert_array_equal(watched.arrays[key], array, err_msg=key)
        np.testing.assert_array_equal(np.array([row[key] for row in rows]), array, err_msg=key)
    assert set(rows[0]) == set(plain.arrays)


class BufferedDiagnostics(ScriptedTorque):
    """Hands out views of one buffer that every step overwrites (a preallocated controller)."""

    def __init__(self, context, torque_of):
        super().__init__(context, torque_of)
        self.buffer = np.zeros(2)

    def compute_torque(self, t, q, v, measured_wrench, measured_task=None):
        self.buffer[:] = [t, -t]
        return super().compute_torque(t, q, v, measured_wrench, measured_task)

    def diagnostics(self):
        return {"s": self.buffer, "last": self.buffer[:1]}


def test_diagnostics_are_copied_into_the_log_at_each_row(two_link, two_link_task):
    simulator, controller = make_simulator(
        two_link, two_link_task, FAR_WALL, lambda t, q, v: np.zeros(2), duration=0.01
    )
    simulator.controller = BufferedDiagnostics(controller.context, controller.torque_of)
    arrays = simulator.run(Q0, np.zeros(2)).arrays
    t = arrays["t"]
    np.testing.assert_array_equal(arrays["ctrl_s"], np.stack([t, -t], axis=1))
    np.testing.assert_array_equal(arrays["s"], arrays["ctrl_s"])
    np.testing.assert_array_equal(arrays["ctrl_last"][:, 0], t)


def test_a_controller_without_a_sliding_variable_logs_nan_and_no_saturation(
    two_link, two_link_task
):
    simulator, _ = make_simulator(
        two_link, two_link_task, WALL, lambda t, q, v: np.zeros(2), duration=0.01
    )
    arrays = simulator.run(Q0, np.zeros(2)).arrays
    assert np.isnan(arrays["s"]).all() and arrays["s"].shape == (11, 2)
    assert not arrays["saturated"].any() and arrays["saturated"].dtype == bool


@pytest.mark.parametrize(
    ("torque", "guards", "message", "rows"),
    [
        (100.0, {"max_torque": 50.0}, "t = 0.0000 s: |τ| = 100 N·m > guards.max_torque = 50.0", 1),
        (np.nan, {}, "t = 0.0000 s: non-finite torque from the controller", 1),
        (200.0, {"max_joint_velocity": 0.5}, "rad/s > guards.max_joint_velocity = 0.5", None),
        (200.0, {"max_penetration": 1e-4}, "m > guards.max_penetration = 0.0001", None),
        (-200.0, {"max_distance": 0.01}, "m from its start > guards.max_distance = 0.01", None),
    ],
)
def test_each_guard_stops_the_run_with_its_message(
    two_link, two_link_task, torque, guards, message, rows
):
    simulator, _ = make_simulator(
        two_link, two_link_task, WALL, lambda t, q, v: np.array([torque, 0.0]),
        duration=0.5, guards=guards,
    )  # fmt: skip
    result = simulator.run(Q0, np.zeros(2))
    assert result.status == "diverged"
    assert result.message.startswith("simulation diverged at t = ") and message in result.message
    if rows is not None:  # the torque guard keeps the row of the torque it rejects
        assert len(result.arrays["t"]) == rows
    else:  # a state guard fires before the row of the state it rejects
        assert 1 < len(result.arrays["t"]) < 501


def test_a_non_finite_state_stops_the_run_before_its_first_row(two_link, two_link_task):
    simulator, _ = make_simulator(
        two_link, two_link_task, WALL, lambda t, q, v: np.zeros(2), duration=0.01
    )
    result = simulator.run(np.array([np.nan, 1.5]), np.zeros(2))
    assert result.status == "diverged" and "non-finite joint state" in result.message
    assert result.arrays == {}


class SameViewDiagnostics(ScriptedTorque):
    """The same views of two buffers at every step, overwritten by each (logged as spans)."""

    def __init__(self, context, torque_of):
        super().__init__(context, torque_of)
        self.buffer = np.zeros((3, 4))
        self.other = np.zeros(2)
        self.flags = np.zeros(2, dtype=bool)
        self.signals = {
            "s": self.buffer[0, :2],
            "row": self.buffer[1],
            "column": self.buffer[:, 2],  # strided
            "matrix": self.buffer[1:, 1:3],
            "other": self.other,
            "flags": self.flags,  # not float: logged by name
        }

    def compute_torque(self, t, q, v, measured_wrench, measured_task=None):
        self.buffer[...] = t * np.arange(12.0).reshape(3, 4) - 1.0
        self.other[:] = [t, 2.0 * t]
        self.flags[:] = [t > 0.004, t <= 0.004]
        return super().compute_torque(t, q, v, measured_wrench, measured_task)

    def diagnostics(self):
        return self.signals


class FreshDiagnostics(SameViewDiagnostics):
    """The same signals as fresh arrays at every call (a plugin that allocates)."""

    def diagnostics(self):
        return {name: np.array(value) for name, value in self.signals.items()}


class SwitchingDiagnostics(SameViewDiagnostics):
    """Its views at some steps, fresh copies or another view of the buffer at others."""

    def diagnostics(self):
        step = len(self.calls)
        if step % 3 == 1:
            return {name: np.array(value) for name, value in self.signals.items()}
        if step % 3 == 2:
            return {**self.signals, "s": self.buffer[0, :2].copy()}
        return self.signals


class LazyDiagnostics(ScriptedTorque):
    """Fills its buffer when asked for its diagnostics, then hands out the same view."""

    def __init__(self, context, torque_of):
        super().__init__(context, torque_of)
        self.buffer = np.zeros(2)
        self.signals = {"s": self.buffer}

    def diagnostics(self):
        t = self.calls[-1] if self.calls else 0.0
        self.buffer[:] = [t, -t]
        return self.signals


def test_diagnostics_are_read_after_the_controller_is_asked_for_them(two_link, two_link_task):
    simulator, controller = make_simulator(
        two_link, two_link_task, FAR_WALL, lambda t, q, v: np.zeros(2), duration=0.01
    )
    simulator.controller = LazyDiagnostics(controller.context, controller.torque_of)
    arrays = simulator.run(Q0, np.zeros(2)).arrays
    np.testing.assert_array_equal(arrays["ctrl_s"], np.stack([arrays["t"], -arrays["t"]], 1))


def test_diagnostics_as_spans_log_the_same_columns_as_diagnostics_read_by_name(
    two_link, two_link_task
):
    simulator, controller = make_simulator(
        two_link, two_link_task, FAR_WALL, lambda t, q, v: np.zeros(2), duration=0.01
    )
    logs = {}
    for kind in (SameViewDiagnostics, FreshDiagnostics, SwitchingDiagnostics):
        simulator.controller = kind(controller.context, controller.torque_of)
        logs[kind] = simulator.run(Q0, np.zeros(2)).arrays
    by_name = logs[FreshDiagnostics]
    for kind in (SameViewDiagnostics, SwitchingDiagnostics):
        assert list(logs[kind]) == list(by_name)
        for key, array in by_name.items():
            assert logs[kind][key].dtype == array.dtype, key
            assert logs[kind][key].shape == array.shape, key
            np.testing.assert_array_equal(logs[kind][key], array, err_msg=f"{kind} {key}")
    t = by_name["t"]
    matrix = t[:, None, None] * np.arange(12.0).reshape(3, 4) - 1.0
    np.testing.assert_array_equal(by_name["ctrl_s"], matrix[:, 0, :2])
    np.testing.assert_array_equal(by_name["ctrl_column"], matrix[:, :, 2])
    np.testing.assert_array_equal(by_name["ctrl_matrix"], matrix[:, 1:, 1:3])
    np.testing.assert_array_equal(by_name["ctrl_other"], np.stack([t, 2.0 * t], axis=1))
    np.testing.assert_array_equal(by_name["ctrl_flags"][:, 0], t > 0.004)
    np.testing.assert_array_equal(by_name["s"], by_name["ctrl_s"])


def test_afsmc_diagnostics_as_spans_log_exactly_what_copies_by_name_do():
    """The paper's controller (views of its buffers) against copies of them: the same log."""
    from afsmc_pin.experiments.runs.build import build_experiment

    config, base_dir = load_config(DEFAULT_CONFIG, ["simulation.duration=0.05"])
    experiment = build_experiment(config, base_dir)
    controller = experiment.controller
    views = controller.diagnostics
    logs = []
    for fresh in (False, True):
        if fresh:  # an instance attribute: every call hands out new arrays
            controller.diagnostics = lambda: {k: np.array(v) for k, v in views().items()}
        controller.reset()
        logs.append(experiment.simulator.run(experiment.q0, experiment.v0).arrays)
    assert list(logs[0]) == list(logs[1])
    for key, array in logs[0].items():
        assert logs[1][key].dtype == array.dtype, key
        np.testing.assert_array_equal(logs[1][key], array, err_msg=key)
