"""Metrics on synthetic signals with known answers."""

from __future__ import annotations

import json

import numpy as np
import pytest

from afsmc_pin.experiments.runs.metrics import (
    compute_metrics,
    first_contact_time,
    force_overshoot_percent,
    settling_time,
    tangential_position_error,
    torque_total_variation_rate,
)

T = np.linspace(0.0, 10.0, 10001)


def test_overshoot_and_settling_of_a_second_order_response():
    F_d = np.full_like(T, 20.0)
    F = 20.0 * (1.0 - np.exp(-T) * np.cos(3.0 * T))
    assert force_overshoot_percent(F, F_d) == pytest.approx(
        100.0 * np.max(-np.exp(-T) * np.cos(3.0 * T)), rel=1e-9
    )
    settle = settling_time(T, F, F_d)
    assert settle is not None
    assert np.all(np.abs(F - F_d)[T >= settle] <= 0.4)
    assert np.abs(F - F_d)[T < settle][-1] > 0.4


def test_never_settling_is_none():
    assert settling_time(T, np.zeros_like(T), np.full_like(T, 20.0)) is None


def test_tangential_error_removes_the_normal_component():
    x = np.array([[0.62, 0.49]])
    x_d = np.array([[0.61, 0.5]])
    error = tangential_position_error(x, x_d, np.array([1.0, 0.0]))
    np.testing.assert_allclose(error, [[0.0, -0.01]], atol=1e-15)


def test_total_variation_rate_of_a_square_wave():
    tau = np.sign(np.sin(2 * np.pi * T + 0.1))[
        :, None
    ]  # 20 jumps of 2 N·m over 10 s, per second: 4
    rate = torque_total_variation_rate(T, tau, after=0.0)
    assert rate[0] == pytest.approx(4.0, rel=0.01)


def test_first_contact_time():
    t = np.arange(5) * 0.1
    assert first_contact_time(t, np.array([0, 0, 1, 1, 0], dtype=bool)) == pytest.approx(0.2)
    assert first_contact_time(t, np.zeros(5, dtype=bool)) is None


def test_metrics_of_a_run_shorter_than_the_variation_window_are_strict_json():
    """A run that diverges at 9 ms has no torque variation after 0.1 s: null, not NaN."""
    t = np.arange(10) * 1e-3
    arrays = {"t": t, "F": np.zeros((10, 1)), "F_d": np.zeros((10, 1)), "tau": np.ones((10, 2)),
              "x": np.zeros((10, 2)), "x_d": np.zeros((10, 2)),
              "in_contact": np.zeros(10, dtype=bool)}  # fmt: skip
    metrics = compute_metrics(arrays, ["x", "z"], np.array([1.0, 0.0]), None, 0.1, "diverged")
    json.dumps(metrics, allow_nan=False)  # raises on NaN
    assert metrics["torque_total_variation_after_0.1s_Nm_per_s"] == [None, None]
    assert metrics["force_overshoot_percent"] is None  # F_d(end) = 0: undefined


def test_stick_slip_metrics_of_a_sticking_joint_and_a_force_cycle():
    """F = 10 + 2 sin(π t); joint 1 stuck while sin(π t + 0.3) > 0, joint 2 moving.

    In the window [5, 10] s joint 1 sticks from 5.905 to 6.905, 7.905 to 8.905 and 9.905 s
    on (2.095 s of 5) and breaks away twice.
    """
    from afsmc_pin.experiments.runs.metrics import stick_slip_metrics

    t = np.arange(0.0, 10.0 + 1e-9, 1e-3)
    F = 10.0 + 2.0 * np.sin(2 * np.pi * 0.5 * t)
    v = np.column_stack([np.where(np.sin(np.pi * t + 0.3) > 0, 0.0, 0.1), np.full(t.size, 0.2)])
    m = stick_slip_metrics(t, F, np.full(t.size, 10.0), v)
    assert m["stick_slip_window_start_s"] == 5.0
    np.testing.assert_allclose(m["stick_slip_force_range_N"], [8.0, 12.0], atol=1e-6)
    np.testing.assert_allclose(m["stick_slip_amplitude_N"], 2.0, atol=1e-6)
    assert m["stick_slip_frequency_Hz"] == pytest.approx(0.5, rel=1e-3)
    np.testing.assert_allclose(m["joint_stuck_fraction"], [2.095 / 5, 0.0], atol=1e-3)
    np.testing.assert_allclose(m["joint_breakaway_rate_Hz"], [0.4, 0.0], atol=1e-3)


def test_the_compile_while_building_is_reported_apart_from_the_simulations(monkeypatch):
    """Kernels a controller loads at construction compile before the simulation's clock:
    ``build_compile_time_s`` reports them (``compile_time_s`` was 0 on a cold first run)."""
    from afsmc_pin.experiments.config import load_config
    from afsmc_pin.experiments.runs import build
    from afsmc_pin.experiments.runs.build import build_experiment
    from afsmc_pin.experiments.runs.run import simulate_experiment

    clock = iter([10.0, 12.5])  # compile_seconds() before and after the build
    monkeypatch.setattr(build, "compile_seconds", lambda: next(clock))
    config, base_dir = load_config(None, ["simulation.duration=0.01"])
    experiment = build_experiment(config, base_dir)
    assert experiment.build_compile_time == 2.5
    metrics = simulate_experiment(experiment, plots=False).metrics
    assert metrics["build_compile_time_s"] == 2.5
    assert "compile_time_s" in metrics
