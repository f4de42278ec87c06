"""The posture drift: a walk along the self-motion, told apart from a lap-periodic posture."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.experiments import load_config, run_experiment
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.experiments.runs.metrics import null_space_posture_vectors
from afsmc_pin.experiments.runs.posture_drift import (
    posture_drift,
    reference_state,
    slope_rate,
)

TIAGO = PROJECT_ROOT / "configs" / "arms" / "new_user" / "tiago_arm_circle.yaml"
H = 1e-3  # log rows 1 ms apart, as 1 ms control
T = np.arange(0.0, 120.0 + H / 2, H)
OMEGA = np.pi  # 2 s laps
DIRECTIONS = np.array([[0.6, 0.8, 0.0], [0.0, 0.0, 1.0]])
WALK = 0.02 / 60.0  # 20 mrad/min along (0.6, 0.8, 0)


def circle_reference(t=T, omega=OMEGA):
    """A 4 cm circle from 1 s at 10 N, the posture q_d held."""
    x_d = 0.02 * np.column_stack([np.cos(omega * t), np.sin(omega * t), np.zeros_like(t)])
    x_d[t < 1.0] = x_d[min(np.searchsorted(t, 1.0), len(t) - 1)]
    F_d = np.full((len(t), 1), 10.0)
    q_d = np.tile([0.1, 0.2, 0.3], (len(t), 1))
    return reference_state(x_d, F_d, q_d)


def laps(t=T, omega=OMEGA, amplitude=0.4):
    """A posture that goes round with the circle: 0.4 rad and a harmonic, e (N, 3)."""
    return amplitude * (
        np.outer(np.sin(omega * t + 0.3), DIRECTIONS[0])
        + 0.5 * np.outer(np.cos(2 * omega * t), DIRECTIONS[1])
    )


def walk(t=T):
    return np.outer(WALK * t, DIRECTIONS[0])


def drift(reference, e, t=T):
    return posture_drift(t, reference, lambda rows: e[rows])


def old_slope_over_the_last_half(t, e):
    """The estimator before: the least-squares slope over the whole last half."""
    window = t >= 0.5 * t[-1]
    return slope_rate(t[window], e[window])


def test_a_lap_periodic_posture_does_not_drift():
    """0.4 rad of self-motion repeating every 2 s lap: 0 (the old slope read 24 mrad/min)."""
    e = laps()
    assert old_slope_over_the_last_half(T, e) > 0.01  # 0.012 rad/min: a false failure
    result = drift(circle_reference(), e)
    assert result.method == "periods" and result.period == pytest.approx(2.0, abs=H)
    assert result.start == pytest.approx(61.0, abs=2.0)
    assert result.rate == pytest.approx(0.0, abs=1e-9)


def test_a_walk_under_the_laps_is_recovered():
    e = laps() + walk()
    assert drift(circle_reference(), e).rate == pytest.approx(0.02, rel=1e-6)
    assert drift(circle_reference(), walk()).rate == pytest.approx(0.02, rel=1e-9)


def test_a_period_that_is_not_a_whole_number_of_rows_errs_within_the_bound():
    """P = 2.00037 s on 1 ms rows: paired rows off by < 1 row, error ≤ A ω h / Δ."""
    omega = 2 * np.pi / 2.00037
    e = laps(omega=omega) + walk()
    result = drift(circle_reference(omega=omega), e)
    separation = T[-1] - result.period - result.start
    bound = 60.0 * 0.4 * (1 + 2 * 0.5) * omega * H / separation  # both harmonics
    assert abs(result.rate - 0.02) <= bound
    assert bound < 0.003  # 2.7 mrad/min, where the old slope erred by 24


def test_a_stroke_out_and_back_is_matched_on_its_way_as_well_as_its_place():
    """x_d = sin: each place is passed twice a period, once each way; only one matches."""
    x_d = np.outer(0.1 * np.sin(OMEGA * T), [1.0, 0.0])
    reference = reference_state(x_d, np.full((len(T), 1), 5.0), np.zeros((len(T), 2)))
    e = laps() + walk()
    result = drift(reference, e)
    assert result.period == pytest.approx(2.0, abs=H)
    assert result.rate == pytest.approx(0.02, rel=1e-6)


def test_a_hold_measures_the_walk_with_the_slope():
    still = reference_state(
        np.zeros((len(T), 3)), np.full((len(T), 1), 10.0), np.zeros((len(T), 3))
    )
    rng = np.random.default_rng(0)
    e = walk() + 1e-4 * rng.standard_normal((len(T), 3))
    result = drift(still, e)
    assert result.method == "hold" and result.start == pytest.approx(60.0)
    assert result.rate == pytest.approx(0.02, rel=1e-3)
    assert drift(still, np.zeros((len(T), 3))).rate == 0.0


def test_a_path_that_stops_is_judged_on_its_hold():
    """A circle until 70 s, then the tool held where it stopped: the hold from 70 s."""
    stopped = T.copy()
    stopped[T > 70.0] = 70.0
    e = laps(stopped) + walk()
    result = drift(circle_reference(stopped), e)
    assert result.method == "hold" and result.start == pytest.approx(70.0, abs=2 * H)
    assert result.rate == pytest.approx(0.02, rel=1e-9)


def test_references_that_never_repeat_are_not_measured():
    """A stroke through the whole last half: its posture cannot be told from a walk."""
    x_d = np.outer(1e-3 * T, [1.0, 0.0, 0.0])
    reference = reference_state(x_d, np.full((len(T), 1), 10.0), np.zeros((len(T), 3)))
    result = drift(reference, walk())
    assert result.rate is None and result.method == "not measured"
    # A path whose laps are longer than half the window: no two periods to compare.
    assert drift(circle_reference(omega=2 * np.pi / 40.0), walk()).rate is None
    assert drift(circle_reference(T[:4]), walk(T[:4]), T[:4]).rate is None  # 2 rows


def test_laps_of_their_own_err_within_the_bound():
    """A limit cycle at 0.3 Hz not locked to the 2 s laps, 10 mrad: ≤ 4 A′ / (ω′ P Δ)."""
    omega = 2 * np.pi * 0.3
    e = walk() + np.outer(0.01 * np.sin(omega * T), DIRECTIONS[1])
    result = drift(circle_reference(), e)
    separation = T[-1] - result.period - result.start
    assert abs(result.rate - 0.02) <= 60.0 * 4 * 0.01 / (omega * 2.0 * separation)


def test_a_tiago_arm_going_round_its_circle_does_not_drift():
    """TIAGo without joint friction, hybrid PID, 8 s: 0.4 rad of self-motion, lap-periodic.

    The slope over the last half read it as a walk of 2.9 rad/min (110 mrad/min on 40 s, 12.6
    on 120 s: a false failure of the 10 mrad/min criterion); between laps it is 0.
    """
    overrides = [
        "simulation.duration=8",
        "controller.type=hybrid_pid",
        "robot.armature=0.0",
        "robot.friction={coulomb: 0.0, viscous: 0.0}",
    ]
    config, base_dir = load_config(TIAGO, overrides)
    result = run_experiment(config, base_dir, plots=False)
    assert result.status == "completed", result.message
    metrics, arrays = result.metrics, result.arrays
    assert metrics["null_space_posture_drift_method"] == "periods"
    assert metrics["null_space_posture_drift_period_s"] == pytest.approx(2.0)
    assert metrics["null_space_posture_drift_rad_per_min"] < 1e-6
    experiment = build_experiment(config, base_dir)
    rows, e = null_space_posture_vectors(experiment.robot, experiment.task, arrays["q"],
                                         arrays["q_d"])  # fmt: skip
    assert np.linalg.norm(e, axis=1).max() > 0.1  # the self-motion goes round, by tenths
    assert old_slope_over_the_last_half(arrays["t"][rows], e) > 0.1
