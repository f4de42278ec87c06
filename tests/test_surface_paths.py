"""Paths on a surface (line, circle, raster) and the minimum-jerk profile they start with."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.contacts import Plane, Sphere, Surface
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
from afsmc_pin.references.tool_orientation import ToolOrientationParams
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
    table = Plane(START_WORLD, NORMAL)
    common = dict(start=START, task=pose_task, surface=table, direction=np.array([1.0, 0, 0]))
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


# --- Paths rolled onto curved surfaces, and a tool that follows the normal -------------------

BALL_CENTRE = np.array([0.45, 0.1, 0.1])
BALL_RADIUS = 0.3
BALL_TOP = BALL_CENTRE + [0.0, 0.0, BALL_RADIUS]
#: Tool z pointing down: a half turn about x from the world frame.
TOOL_DOWN = np.array([np.pi, 0.0, 0.0])


class UserBall(Surface):  # a user surface: only signed_distance and normal_at
    @classmethod
    def from_params(cls, params, **context):
        raise NotImplementedError

    def __init__(self, centre, radius):
        self.centre, self.radius = centre, radius

    def signed_distance(self, position_world):
        return float(np.linalg.norm(position_world - self.centre)) - self.radius

    def normal_at(self, position_world):
        offset = position_world - self.centre
        return offset / np.linalg.norm(offset)


def _rotation(phi):
    from afsmc_pin.robot.so3 import exp3_into

    out = np.empty((3, 3))
    exp3_into(np.ascontiguousarray(phi, dtype=float), out)
    return out


@pytest.fixture(scope="module")
def curved_paths(pose_task):
    from afsmc_pin.contacts import Cylinder

    ball = Sphere(BALL_CENTRE, BALL_RADIUS)
    rod = Cylinder(np.array([0.45, 0.0, 0.1]), np.array([0.0, 1.0, 0.0]), 0.1)
    rod_top = np.array([0.45, 0.1, 0.2])
    down = dict(task=pose_task, direction=np.array([1.0, 0.0, 0.0]), start_time=0.5)
    return {
        "ball_line": LinePath(np.r_[BALL_TOP, TOOL_DOWN], surface=ball, length=0.24,
                              duration=4.0, orientation="normal", **down),
        "ball_raster": RasterPath(np.r_[BALL_TOP, TOOL_DOWN], surface=ball, length=0.1,
                                  spacing=0.03, lines=3, scan_duration=1.0, step_duration=0.5,
                                  orientation="normal", **down),
        "user_ball_line": LinePath(np.r_[BALL_TOP, TOOL_DOWN], surface=UserBall(BALL_CENTRE, BALL_RADIUS),
                                   length=0.24, duration=4.0, orientation="normal", **down),
        "rod_circle": CirclePath(np.r_[rod_top, TOOL_DOWN], surface=rod, radius=0.03, period=2.0,
                                 orientation="normal", **down),
        "rod_circle_tilted": CirclePath(
            np.r_[rod_top, TOOL_DOWN], surface=rod, radius=0.03, period=2.0, orientation="normal",
            tool=ToolOrientationParams(tilt=10.0, align_duration=0.4), **down,
        ),
    }  # fmt: skip


def test_a_line_on_a_ball_is_the_great_circle_arc_of_its_length(curved_paths):
    line = curved_paths["ball_line"]
    times = np.linspace(0.0, 6.0, 601)
    points = line.sample(times).value[:, :3]
    # On the ball within the interpolation's resolution, all the way.
    np.testing.assert_allclose(
        np.linalg.norm(points - BALL_CENTRE, axis=1), BALL_RADIUS, atol=1e-12
    )
    # It ends 24 cm of arc from the top, in the plane of x and the normal (a great circle).
    angle = 0.24 / BALL_RADIUS
    end = BALL_CENTRE + BALL_RADIUS * np.array([np.sin(angle), 0.0, np.cos(angle)])
    np.testing.assert_allclose(line.sample(4.5).value[:3], end, atol=1e-12)
    arc = np.sum(
        np.linalg.norm(
            np.diff(line.sample(np.linspace(0.5, 4.5, 40001)).value[:, :3], axis=0), axis=1
        )
    )
    assert arc == pytest.approx(0.24, rel=1e-8)


def test_a_user_surface_rolls_the_same_path_from_distance_and_normal_alone(curved_paths):
    times = np.linspace(0.0, 5.0, 51)
    exact, user = (
        curved_paths["ball_line"].sample(times),
        curved_paths["user_ball_line"].sample(times),
    )
    np.testing.assert_allclose(user.value[:, :3], exact.value[:, :3], atol=1e-9)
    # The tool is near a half turn from the world frame, where log3 loses about 1e-8 rad.
    for mine, theirs in zip(user.value[:, 3:], exact.value[:, 3:], strict=True):
        np.testing.assert_allclose(_rotation(mine), _rotation(theirs), atol=1e-7)
    np.testing.assert_allclose(user.rate, exact.rate, atol=1e-6)
    np.testing.assert_allclose(user.acceleration, exact.acceleration, atol=1e-4)


def test_a_circle_on_a_cylinder_is_a_circle_on_the_unrolled_cylinder(curved_paths):
    points = curved_paths["rod_circle"].sample(np.linspace(0.0, 20.0, 2001)).value[:, :3]
    across = (points - [0.45, 0.0, 0.1])[:, [0, 2]]
    np.testing.assert_allclose(np.linalg.norm(across, axis=1), 0.1, atol=1e-12)
    unrolled = np.c_[0.1 * np.arctan2(across[:, 0], across[:, 1]), points[:, 1] - 0.1]
    np.testing.assert_allclose(np.linalg.norm(unrolled - [0.03, 0.0], axis=1), 0.03, atol=1e-9)


@pytest.mark.parametrize("name", ["ball_line", "ball_raster", "rod_circle", "rod_circle_tilted"])
def test_rolled_paths_and_orientations_have_consistent_rates(curved_paths, name):
    """Position rates are derivatives of the values; orientation rates are ω_d and ω̇_d."""
    path, h = curved_paths[name], 1e-5
    for t in (0.3, 0.7, 1.2, 1.9, 2.6, 3.3, 4.4):
        minus, centre, plus = (path.sample(t + d) for d in (-h, 0.0, h))
        np.testing.assert_allclose(
            centre.rate[:3], (plus.value - minus.value)[:3] / (2 * h), atol=1e-8
        )
        np.testing.assert_allclose(
            centre.acceleration, (plus.rate - minus.rate) / (2 * h), atol=1e-5
        )
        # ω_d: the world angular velocity of R_d (from the rotations, not the angles); a
        # wider step, as log3 near a half turn (the tool points down) loses 1e-8 rad.
        later, earlier = path.sample(t + 1e-3), path.sample(t - 1e-3)
        spin = (_rotation(later.value[3:]) - _rotation(earlier.value[3:])) / 2e-3
        spin = spin @ _rotation(centre.value[3:]).T
        np.testing.assert_allclose(centre.rate[3:], [spin[2, 1], spin[0, 2], spin[1, 0]], atol=2e-5)


@pytest.mark.parametrize(
    ("name", "tilt"),
    [("ball_line", 0.0), ("ball_raster", 0.0), ("rod_circle", 0.0), ("rod_circle_tilted", 10.0)],
)
def test_the_tool_axis_keeps_its_tilt_to_the_inward_normal(curved_paths, name, tilt):
    path = curved_paths[name]
    samples = path.sample(np.linspace(0.5, 8.0, 151))
    for value in samples.value:
        axis = _rotation(value[3:]) @ [0.0, 0.0, 1.0]
        inward = -path.surface.normal_at(value[:3])
        angle = np.degrees(np.arccos(np.clip(axis @ inward, -1.0, 1.0)))
        assert angle == pytest.approx(tilt, abs=1e-5)  # log3 near a half turn: 1e-8 rad


def test_orientation_normal_needs_the_rotation_axes_and_a_tool_axis_into_the_surface(pose_task):
    ball = Sphere(BALL_CENTRE, BALL_RADIUS)
    position_task = TaskSpace(RobotModel.from_example_robot_data("ur5"), "tool0", ["x", "y", "z"])
    with pytest.raises(ConfigError, match="need rx, ry and rz"):
        LinePath(
            BALL_TOP, position_task, ball, np.array([1.0, 0, 0]), 0.1, 1.0, orientation="normal"
        )
    with pytest.raises(ConfigError, match="tool.axis: .*points away from the surface"):
        LinePath(np.r_[BALL_TOP, 0.0, 0.0, 0.0], pose_task, ball, np.array([1.0, 0, 0]), 0.1, 1.0,
                 orientation="normal")  # fmt: skip
    with pytest.raises(ConfigError, match="give orientation: normal"):
        build_plugin(
            REFERENCES, {"type": "line", "direction": [1, 0, 0], "length": 0.1, "duration": 1.0,
                         "tool": {"tilt": 5}},
            "references.position", size=6, start=np.r_[BALL_TOP, TOOL_DOWN],
            config_key="references.position", task=pose_task, surface=ball, position_world=BALL_TOP,
        )  # fmt: skip
