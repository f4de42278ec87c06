"""Paths on a surface (line, circle, raster) and the minimum-jerk profile they start with."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.contacts import Plane, Sphere
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.references import (
    REFERENCES,
    CirclePath,
    LinePath,
    MinimumJerk,
    RasterPath,
    minimum_jerk_profile,
)
from afsmc_pin.registry import build_plugin
from afsmc_pin.robot import RobotModel, TaskSpace

#: A table tilted 30° about x, through the start point.
TILT = np.deg2rad(30.0)
NORMAL = np.array([0.0, -np.sin(TILT), np.cos(TILT)])
START_WORLD = np.array([0.45, 0.05, 0.40])
START = np.r_[START_WORLD, 0.0, 0.0, 0.0]


@pytest.fixture(scope="module")
def pose_task() -> TaskSpace:
    ur5 = RobotModel.from_example_robot_data("ur5")
    return TaskSpace(ur5, "tool0", ["x", "y", "z", "rx", "ry", "rz"])


@pytest.fixture(scope="module")
def paths(pose_task):
    common = dict(start=START, task=pose_task, normal=NORMAL, direction=np.array([1.0, 0, 0]))
    return {
        "line": LinePath(**common, length=0.1, duration=2.0, start_time=0.5),
        "circle": CirclePath(**common, radius=0.025, period=2.0, ramp_time=1.0, start_time=0.5),
        "raster": RasterPath(
            **common,
            length=0.08,
            spacing=0.02,
            lines=3,
            scan_duration=1.5,
            step_duration=0.5,
            start_time=0.5,
        ),  # fmt: skip
    }


@pytest.mark.parametrize("name", ["line", "circle", "raster"])
def test_derivatives_match_finite_differences(paths, name):
    path, h = paths[name], 1e-5
    for t in (0.7, 1.2, 1.9, 2.6, 3.3, 4.9):
        minus, centre, plus = (path.sample(t + d) for d in (-h, 0.0, h))
        np.testing.assert_allclose(centre.rate, (plus.value - minus.value) / (2 * h), atol=1e-8)
        np.testing.assert_allclose(
            centre.acceleration, (plus.rate - minus.rate) / (2 * h), atol=1e-6
        )


@pytest.mark.parametrize("name", ["line", "circle", "raster"])
def test_paths_start_at_rest_and_stay_in_the_tangent_plane(paths, name):
    path = paths[name]
    for t in (0.0, 0.5):
        sample = path.sample(t)
        np.testing.assert_allclose(sample.value, START, atol=1e-15)
        np.testing.assert_allclose(sample.rate, 0.0, atol=1e-15)
        np.testing.assert_allclose(sample.acceleration, 0.0, atol=1e-15)
    for t in np.linspace(0.0, 6.0, 61):
        sample = path.sample(t)
        assert (sample.value[:3] - START_WORLD) @ NORMAL == pytest.approx(0.0, abs=1e-15)
        assert sample.rate[:3] @ NORMAL == pytest.approx(0.0, abs=1e-15)
        np.testing.assert_allclose(sample.value[3:], 0.0, atol=1e-15)  # orientation held


def test_line_is_a_minimum_jerk_stroke_along_the_projected_direction(paths):
    line = paths["line"]
    np.testing.assert_allclose(line.sample(2.5).value[:3], START_WORLD + [0.1, 0, 0], atol=1e-15)
    middle = line.sample(1.5)
    np.testing.assert_allclose(middle.value[:3], START_WORLD + [0.05, 0, 0], atol=1e-15)
    # Peak speed of the minimum-jerk profile: 15/8 × length / duration.
    assert middle.rate[0] == pytest.approx(15 / 8 * 0.1 / 2.0)


def test_circle_keeps_its_radius_and_reaches_full_speed_after_the_ramp(paths):
    circle = paths["circle"]
    u, w = circle.basis.T
    centre = START_WORLD + 0.025 * u
    for t in np.linspace(0.0, 6.0, 37):
        assert np.linalg.norm(circle.sample(t).value[:3] - centre) == pytest.approx(0.025)
    speed = np.linalg.norm(circle.sample(3.0).rate[:3])
    assert speed == pytest.approx(0.025 * 2 * np.pi / 2.0, rel=1e-12)
    # Counter-clockwise seen from free space: (p − c) × ṗ points along the outward normal.
    assert np.cross(u, w) @ NORMAL == pytest.approx(1.0)
    sample = circle.sample(3.0)
    spin = np.cross(sample.value[:3] - centre, sample.rate[:3])
    np.testing.assert_allclose(spin, 0.025 * speed * NORMAL, atol=1e-15)


def test_raster_visits_its_zigzag_corners(paths):
    raster = paths["raster"]
    u, w = raster.basis.T
    # Scan (1.5 s), step (0.5 s), scan, step, scan: corners at the segment ends.
    expected = [(1.5, 0.08, 0.0), (2.0, 0.08, 0.02), (3.5, 0.0, 0.02), (4.0, 0.0, 0.04)]
    for duration, along, across in expected:
        value = raster.sample(0.5 + duration).value[:3]
        np.testing.assert_allclose(value, START_WORLD + along * u + across * w, atol=1e-15)
    np.testing.assert_allclose(
        raster.sample(9.0).value[:3], START_WORLD + 0.08 * u + 0.04 * w, atol=1e-15
    )


def test_minimum_jerk_profile_and_reference():
    assert minimum_jerk_profile(0.5).value == pytest.approx(0.5)
    for tau in (0.0, 1.0):
        profile = minimum_jerk_profile(tau)
        assert profile.rate == 0.0 and profile.acceleration == 0.0
    move = MinimumJerk(np.array([0.0]), np.array([10.0]), duration=0.5, start_time=0.2)
    assert move.sample(0.1).value[0] == 0.0
    assert move.sample(0.45).value[0] == pytest.approx(5.0)
    assert move.sample(1.0).value[0] == 10.0


def test_paths_build_from_a_config_on_the_estimated_surface(pose_task):
    ball = Sphere(np.array([0.45, 0.05, 0.1]), 0.3)
    circle = build_plugin(
        REFERENCES,
        {"type": "circle", "direction": [1, 0, 0], "radius": 0.02, "period": 1.0},
        "references.position",
        size=6, start=START, config_key="references.position",
        task=pose_task, surface=ball, position_world=START_WORLD,
    )  # fmt: skip
    # The tangent plane at the top of the ball: normal +z.
    np.testing.assert_allclose(circle.normal, [0.0, 0.0, 1.0], atol=1e-12)


def test_bad_paths_are_config_errors(pose_task):
    table = Plane(START_WORLD, np.array([0.0, 0.0, 1.0]))
    context = dict(
        size=6, start=START, config_key="references.position",
        task=pose_task, surface=table, position_world=START_WORLD,
    )  # fmt: skip
    with pytest.raises(ConfigError, match="references.position.direction: .*parallel to the"):
        build_plugin(
            REFERENCES, {"type": "line", "direction": [0, 0, 2], "length": 0.1, "duration": 1.0},
            "references.position", **context,
        )  # fmt: skip
    with pytest.raises(ConfigError, match=r"references.position.direction: .*has zero length"):
        build_plugin(
            REFERENCES, {"type": "circle", "direction": [0, 0, 0], "radius": 0.05, "period": 1},
            "references.position", **context,
        )  # fmt: skip
    with pytest.raises(ConfigError, match="references.position.radius"):
        build_plugin(
            REFERENCES, {"type": "circle", "direction": [1, 0, 0], "radius": -1, "period": 1},
            "references.position", **context,
        )  # fmt: skip
    with pytest.raises(ConfigError, match="use it in references.position"):
        build_plugin(
            REFERENCES, {"type": "line", "direction": [1, 0, 0], "length": 0.1, "duration": 1},
            "references.posture", size=6, start=np.zeros(6), config_key="references.posture",
        )  # fmt: skip
    # A planar arm (task x, z) cannot follow a circle on a table (it needs y too).
    planar3 = RobotModel.from_urdf(PROJECT_ROOT / "urdf" / "planar3.urdf")
    planar_task = TaskSpace(planar3, "tool", ["x", "z"])
    with pytest.raises(ConfigError, match=r"the path moves along ŵ = .*task axes \['x', 'z'\]"):
        build_plugin(
            REFERENCES, {"type": "circle", "direction": [1, 0, 0], "radius": 0.02, "period": 1},
            "references.position", size=2, start=np.array([0.45, 0.4]),
            config_key="references.position", task=planar_task, surface=table,
            position_world=START_WORLD,
        )  # fmt: skip
