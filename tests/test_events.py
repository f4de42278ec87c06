"""Scheduled events: validation, each kind does what it says, logging and recovery metrics."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import run_nominal

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.runs.metrics import event_metrics
from afsmc_pin.robot import RobotModel, RobotState
from afsmc_pin.simulation import build_event_schedule
from afsmc_pin.simulation.event_schedule import EventSchedule

CONTACT = {"type": "linear_spring", "stiffness": 1.0e4}
WALL = {"type": "plane", "point": [0.61, 0.0, 0.0], "normal": [-1.0, 0.0, 0.0]}
FAST = ["simulation.duration=1.0", "controller.period=1e-3", "simulation.step=1e-3"]


def schedule(two_link: RobotModel, *events: dict, contact=CONTACT, duration=2.0) -> EventSchedule:
    return build_event_schedule(list(events), duration, contact, WALL, two_link, "tool", 0)


def inside(x: float) -> np.ndarray:
    return np.array([0.61 + x, 0.0, 0.0])


def test_stiffness_scale_acts_from_its_start_and_reverts_after_its_duration(two_link):
    events = schedule(two_link, {"type": "environment", "at": 0.5, "duration": 0.5,
                                 "scale": {"stiffness": 5.0}})  # fmt: skip
    model = events.update(0.0)  # the first update always builds the environment
    forces = [model.contact_force(inside(1e-3), np.zeros(3)).force_on_environment[0]]
    for t in (0.5, 0.9, 1.0):
        model = events.update(t) or model  # None: nothing started or ended
        forces.append(model.contact_force(inside(1e-3), np.zeros(3)).force_on_environment[0])
    np.testing.assert_allclose(forces, [10.0, 50.0, 50.0, 10.0], rtol=1e-12)


def test_surface_point_set_moves_the_wall_and_friction_is_a_parameter(two_link):
    contact = {**CONTACT, "friction": {"coulomb": 0.5}}
    events = schedule(two_link, {"type": "environment", "at": 0.0,
                                 "set": {"point": [0.612, 0.0, 0.0], "coulomb": 0.1}},
                      contact=contact)  # fmt: skip
    model = events.update(0.0)
    assert model.surface.penetration(inside(3e-3)) == pytest.approx(1e-3, abs=1e-12)
    assert model.friction.coulomb == 0.1


def test_gap_withdraws_the_surface_for_its_duration(two_link):
    events = schedule(two_link, {"type": "gap", "at": 0.2, "duration": 0.01, "depth": 0.005})
    assert events.update(0.0).contact_force(inside(2e-3), np.zeros(3)).in_contact
    opened = events.update(0.2).contact_force(inside(2e-3), np.zeros(3))
    assert not opened.in_contact and opened.penetration == pytest.approx(-3e-3, abs=1e-12)
    assert events.update(0.205) is None  # still open, nothing rebuilt
    assert events.update(0.21).contact_force(inside(2e-3), np.zeros(3)).in_contact


@pytest.mark.parametrize(
    ("event", "expected"),
    [
        ({"type": "sensor_bias", "value": [1.0, -2.0, 0.5]}, [21.0, -2.0, 0.5]),
        ({"type": "sensor_drift", "rate": [4.0, 0.0, 0.0]}, [22.0, 0.0, 0.0]),  # at t = 0.5
        ({"type": "sensor_dropout", "hold": "zeros"}, [0.0, 0.0, 0.0]),
        ({"type": "sensor_dropout", "hold": "last"}, [7.0, 0.0, 0.0]),
        ({"type": "sensor_saturation", "limit": 15.0}, [15.0, 0.0, 0.0]),
    ],
)
def test_each_sensor_fault_corrupts_the_measurement_while_active(two_link, event, expected):
    events = schedule(two_link, {"at": 0.0, "duration": 1.0, **event})
    events._previous = np.array([7.0, 0.0, 0.0])  # the report of the step before
    np.testing.assert_allclose(events.measure(0.5, np.array([20.0, 0, 0])), expected, atol=1e-12)
    np.testing.assert_allclose(events.measure(1.0, np.array([20.0, 0, 0])), [20.0, 0, 0])


def test_sensor_noise_has_its_standard_deviation(two_link):
    events = schedule(two_link, {"type": "sensor_noise", "at": 0.0, "std": 0.5})
    samples = np.array([events.measure(0.1, np.zeros(3)) for _ in range(4000)])
    np.testing.assert_allclose(samples.std(axis=0), 0.5, rtol=0.05)


def test_push_maps_the_wrench_through_the_frame_jacobian(two_link, two_link_task):
    events = schedule(two_link, {"type": "push", "at": 0.1, "duration": 0.1, "force": [0, 0, 5.0]})
    q = np.array([-0.787, 1.574])
    jacobian = RobotState(two_link, two_link_task, q, np.zeros(2)).jacobian_world_aligned[:3]
    assert events.external_torque(0.0, q) == 0.0
    np.testing.assert_allclose(events.external_torque(0.15, q), jacobian.T @ [0, 0, 5.0],
                               atol=1e-12)  # fmt: skip


@pytest.mark.parametrize(
    ("event", "key", "fragment"),
    [
        ({"type": "quake", "at": 0.1}, "events.0.type", "known: environment, gap, push"),
        ({"type": "gap", "at": 3.0, "duration": 0.01, "depth": 0.01}, "events.0.at", "within"),
        ({"type": "gap", "at": 1.0, "duration": 1.5, "depth": 0.01}, "events.0.duration", "after"),
        ({"type": "environment", "at": 0.1, "set": {"stifness": 1.0}},
         "events.0.set.stifness", "known: coulomb, normal, point"),
        ({"type": "environment", "at": 0.1, "set": {"stiffness": -1.0}}, "events.0",
         "invalid environment"),
        ({"type": "environment", "at": 0.1}, "events.0", "give 'set'"),
        ({"type": "environment", "at": 0.1, "scale": {"coulomb": 2.0}}, "events.0", "use 'set'"),
        ({"type": "push", "at": 0.1, "duration": 0.1, "force": [1, 0, 0], "frame": "nope"},
         "events.0.frame", "is not in the model"),
        ({"type": "sensor_noise", "at": 0.1, "std": float("nan")}, "events.0.std", ""),
    ],
)  # fmt: skip
def test_bad_events_are_config_errors_naming_the_key(two_link, event, key, fragment):
    with pytest.raises(ConfigError) as error:
        schedule(two_link, event)
    assert error.value.key == key and fragment in error.value.message


def test_event_metrics_peak_and_recovery_from_the_true_force():
    t = np.arange(0.0, 3.0, 0.01)
    F_true = np.full(t.shape, 20.0)
    F_true[(t >= 1.0) & (t < 1.3)] = 30.0  # leaves the band for 0.3 s after the event
    arrays = {"t": t, "F_measured": np.zeros((t.size, 1)), "F": F_true[:, None],
              "F_d": np.full((t.size, 1), 20.0)}  # fmt: skip
    events = [{"type": "gap", "start": 1.0, "end": 1.01}, {"type": "sensor_bias", "start": 2.0}]
    gap, bias = event_metrics(arrays, events)
    assert gap["force_error_peak_N"] == pytest.approx(10.0)
    assert gap["recovery_time_s"] == pytest.approx(0.3)
    assert bias["recovery_time_s"] == 0.0  # the sensor lied, the force did not move


def test_a_run_with_events_logs_them_and_shows_each_effect():
    result = run_nominal([*FAST, "events=[{type: gap, at: 0.5, duration: 0.01, depth: 0.005},"
                          " {type: sensor_bias, at: 0.7, value: [5.0, 0, 0]}]"])  # fmt: skip
    assert result.status == "completed"
    assert [e["type"] for e in result.meta["events"]] == ["gap", "sensor_bias"]
    t, a = result.arrays["t"], result.arrays
    gap = np.flatnonzero((t >= 0.5) & (t < 0.51))
    assert not a["in_contact"][gap].any() and np.all(a["F"][gap] == 0.0)
    biased = t >= 0.7
    # The measured force is the true one plus the bias, along the inward normal (+x).
    np.testing.assert_allclose(a["F_measured"][biased] - a["F"][biased], 5.0, atol=1e-9)
    assert [e["type"] for e in result.metrics["events"]] == ["gap", "sensor_bias"]


def test_a_reference_event_changes_the_set_point_from_its_time_on():
    result = run_nominal(
        [*FAST, "events=[{type: reference, at: 0.5, force: {type: constant, value: 30.0}}]"]
    )
    t, F_d = result.arrays["t"], result.arrays["F_d"][:, 0]
    np.testing.assert_allclose(F_d[t < 0.5], 20.0)
    np.testing.assert_allclose(F_d[t >= 0.5], 30.0)
    # The controller follows the new set-point: the force rises past the old one.
    assert result.arrays["F"][-1, 0] > 21.0
    assert result.meta["events"][0]["force"] == {"type": "constant", "value": 30.0}


def test_a_reference_event_has_no_duration_and_names_a_reference(two_link):
    with pytest.raises(ConfigError, match="no 'duration'"):
        schedule(two_link, {"type": "reference", "at": 0.5, "duration": 0.1,
                            "force": {"type": "constant", "value": 3.0}})  # fmt: skip
    with pytest.raises(ConfigError, match="give 'force'"):
        schedule(two_link, {"type": "reference", "at": 0.5})


def test_a_push_moves_the_arm_only_from_its_start():
    quiet = run_nominal(FAST).arrays
    pushed = run_nominal(
        [*FAST, "events=[{type: push, at: 0.5, duration: 0.1, force: [0.0, 0.0, -50.0]}]"]
    ).arrays
    t = quiet["t"]
    np.testing.assert_allclose(pushed["x"][t <= 0.5], quiet["x"][t <= 0.5], atol=1e-12)
    # Pushed down (−z) while the reference rises along z: the arm lags behind.
    assert np.max(quiet["x"][:, 1] - pushed["x"][:, 1]) > 1e-3


def test_a_push_works_on_arms_with_continuous_joints_and_shared_frame_names():
    """Kinova: continuous joints (the Jacobian takes Pinocchio's configuration); Z1: its tool
    frame name is shared by a link and a joint (the push acts at the link)."""
    from afsmc_pin.experiments.config import PROJECT_ROOT, load_config
    from afsmc_pin.experiments.runs.build import build_experiment
    from afsmc_pin.experiments.runs.run import simulate_experiment

    arms = PROJECT_ROOT / "configs" / "arms" / "example_robot_data"
    push = "events=[{type: push, at: 0.02, duration: 0.02, force: [0.0, 0.0, -5.0]}]"
    for name in ("kinova", "z1"):
        config = load_config(arms / f"{name}.yaml", [push, "simulation.duration=0.06"])
        result = simulate_experiment(build_experiment(*config))
        assert result.status == "completed", (name, result.message)
        assert [event["type"] for event in result.meta["events"]] == ["push"]
