"""Plane, sphere and cylinder: signed distance, outward normals, config errors."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.contacts import SURFACES, Cylinder, KelvinVoigt, Plane, Sphere
from afsmc_pin.controllers.environment_estimate import EnvironmentEstimate
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.registry import build_plugin
from afsmc_pin.robot import RobotModel, TaskSpace

SURFACE_CASES = {
    "tilted_plane": Plane(np.array([0.1, 0.2, 0.3]), np.array([1.0, -2.0, 2.0])),
    "ball": Sphere(np.array([0.5, 0.0, 0.2]), 0.15),
    "bowl": Sphere(np.array([0.5, 0.0, 0.2]), 0.15, inside=True),
    "rod": Cylinder(np.array([0.4, 0.1, 0.0]), np.array([0.0, 1.0, 1.0]), 0.05),
    "bore": Cylinder(np.array([0.4, 0.1, 0.0]), np.array([0.0, 1.0, 1.0]), 0.05, inside=True),
}


def gradient(surface, point: np.ndarray, step: float = 1e-7) -> np.ndarray:
    """Central finite difference of the signed distance."""
    return np.array(
        [
            (surface.signed_distance(point + step * e) - surface.signed_distance(point - step * e))
            / (2 * step)
            for e in np.eye(3)
        ]
    )


@pytest.mark.parametrize("name", SURFACE_CASES)
def test_normal_is_the_unit_gradient_of_the_signed_distance(name):
    surface = SURFACE_CASES[name]
    rng = np.random.default_rng(1)
    for point in np.array([0.45, 0.05, 0.2]) + rng.normal(0.0, 0.04, (20, 3)):
        normal = surface.normal_at(point)
        assert np.linalg.norm(normal) == pytest.approx(1.0, abs=1e-12)
        np.testing.assert_allclose(normal, gradient(surface, point), atol=1e-6)


@pytest.mark.parametrize("name", SURFACE_CASES)
def test_stepping_along_the_normal_changes_the_distance_by_the_step(name):
    surface = SURFACE_CASES[name]
    point = np.array([0.47, 0.03, 0.24])
    normal = surface.normal_at(point)
    distance = surface.signed_distance(point)
    # Back onto the surface, then 2 mm into the material: penetration 2 mm.
    inside = point - (distance + 2e-3) * normal
    assert surface.penetration(inside) == pytest.approx(2e-3, abs=1e-12)
    np.testing.assert_allclose(surface.normal_at(inside), normal, atol=1e-12)


def test_ball_and_bowl_are_the_two_sides_of_one_sphere():
    ball, bowl = SURFACE_CASES["ball"], SURFACE_CASES["bowl"]
    point = np.array([0.5, 0.0, 0.2 + 0.1])  # 5 cm inside the sphere
    assert ball.signed_distance(point) == pytest.approx(-0.05)
    assert bowl.signed_distance(point) == pytest.approx(0.05)
    np.testing.assert_allclose(ball.normal_at(point), [0.0, 0.0, 1.0])
    np.testing.assert_allclose(bowl.normal_at(point), [0.0, 0.0, -1.0])
    # The centre has no closest point: a fixed, documented normal, never NaN.
    assert np.all(np.isfinite(ball.normal_at(ball.center)))


def test_cylinder_normal_is_radial_and_perpendicular_to_the_axis():
    rod = SURFACE_CASES["rod"]
    point = rod.point + 0.3 * rod.axis + np.array([0.08, 0.0, 0.0])
    np.testing.assert_allclose(rod.normal_at(point), [1.0, 0.0, 0.0], atol=1e-12)
    assert rod.signed_distance(point) == pytest.approx(0.03)
    on_axis = rod.normal_at(rod.point + 0.1 * rod.axis)
    assert abs(on_axis @ rod.axis) < 1e-12 and np.linalg.norm(on_axis) == pytest.approx(1.0)


def test_force_on_a_ball_acts_along_the_local_normal():
    ball = SURFACE_CASES["ball"]
    model = KelvinVoigt(ball, stiffness=1e4, damping=0.0)
    direction = np.array([0.0, 0.6, 0.8])
    point = ball.center + (ball.radius - 1e-3) * direction
    force = model.contact_force(point, np.zeros(3)).force_on_environment
    np.testing.assert_allclose(force, -10.0 * direction, atol=1e-9)


@pytest.mark.parametrize(
    ("section", "message"),
    [
        (
            {"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 0]},
            r"environment.surface.normal: .*normal \[0.0, 0.0, 0.0\] has zero length",
        ),
        (
            {"type": "cylinder", "point": [0, 0, 0], "axis": [0, 0, 0], "radius": 0.1},
            r"environment.surface.axis: .*zero length",
        ),
        ({"type": "sphere", "center": [0, 0, 0], "radius": 0.0}, "environment.surface.radius"),
        ({"type": "sphere", "center": [0, 0], "radius": 0.1}, "environment.surface.center"),
        ({"type": "torus"}, "unknown surface 'torus'.*cylinder, plane, sphere"),
    ],
)
def test_bad_surface_sections_name_the_key(section, message):
    with pytest.raises(ConfigError, match=message):
        build_plugin(SURFACES, section, "environment.surface")


def test_controller_force_direction_follows_the_estimated_normal_at_the_contact_point():
    planar3 = RobotModel.from_urdf(PROJECT_ROOT / "urdf" / "planar3.urdf")
    task = TaskSpace(planar3, "tool", ["x", "z"])
    ball = Sphere(np.array([0.9, 0.0, 0.1]), 0.3)
    estimate = EnvironmentEstimate(ball, stiffness=2e4)
    for angle in (np.pi, 0.8 * np.pi, 1.2 * np.pi):  # points on the ball's left side
        outward = np.array([np.cos(angle), 0.0, np.sin(angle)])
        directions = estimate.force_directions(ball.center + 0.3 * outward, task)
        np.testing.assert_allclose(directions.direction_world, [-outward], atol=1e-12)
        # Eq. (4): K̂ = k̂ d̂ᵀ in the task coordinates (x, z).
        np.testing.assert_allclose(directions.K_hat, [2e4 * -outward[[0, 2]]], atol=1e-9)


@pytest.mark.parametrize(
    "surface",
    [
        Plane(np.array([0.1, 0.0, 0.3]), np.array([0.0, 0.3, 1.0])),
        Sphere(np.array([0.45, 0.1, 0.1]), 0.3),
        Sphere(np.array([0.0, 0.0, 0.5]), 0.4, inside=True),
        Cylinder(np.array([0.4, 0.0, 0.1]), np.array([0.2, 1.0, 0.1]), 0.1),
    ],
    ids=["plane", "ball", "bowl", "rod"],
)
def test_closest_point_and_normal_rates_match_the_interface_from_distance_and_normal(surface):
    """The closed forms equal what Surface derives from signed_distance and normal_at."""
    from afsmc_pin.geometry.surface import Surface

    rng = np.random.default_rng(4)
    for _ in range(5):
        point = np.array([0.4, 0.05, 0.35]) + 0.05 * rng.standard_normal(3)
        closest = surface.closest_point(point)
        np.testing.assert_allclose(closest, Surface.closest_point(surface, point), atol=1e-12)
        assert surface.signed_distance(closest) == pytest.approx(0.0, abs=1e-12)
        # Along a curve on the surface through that point (velocity in the tangent plane).
        normal = surface.normal_at(closest)
        velocity = np.cross(normal, rng.standard_normal(3))
        acceleration = rng.standard_normal(3)
        exact = surface.normal_rates(closest, velocity, acceleration)
        numeric = Surface.normal_rates(surface, closest, velocity, acceleration)
        np.testing.assert_allclose(exact.normal, normal, atol=1e-12)
        # Finite differences of step 0.1 mm: O(step²) errors, ≈ 1e-6 relative here.
        for mine, theirs in (
            (exact.rate, numeric.rate),
            (exact.acceleration, numeric.acceleration),
        ):
            assert np.linalg.norm(mine - theirs) <= 1e-5 * np.linalg.norm(mine) + 1e-9
