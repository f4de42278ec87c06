"""Kelvin-Voigt, Hunt-Crossley and tangential friction: force laws, no adhesion, dissipation."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.contacts import (
    FrictionalContact,
    FrictionParams,
    HuntCrossley,
    KelvinVoigt,
    LinearSpring,
    Plane,
    Sphere,
    build_contact_model,
)
from afsmc_pin.exceptions import ConfigError

#: A table at z = 0.4 m, outward normal up.
TABLE = Plane(np.array([0.0, 0.0, 0.4]), np.array([0.0, 0.0, 1.0]))


def at_depth(depth: float) -> np.ndarray:
    """A point ``depth`` [m] below the table surface."""
    return np.array([0.3, -0.1, 0.4 - depth])


def down(speed: float) -> np.ndarray:
    """Velocity ``speed`` [m/s] into the table (negative: withdrawing)."""
    return np.array([0.0, 0.0, -speed])


# ------------------------------------------------------------------------------ force laws
def test_kelvin_voigt_is_spring_plus_damper_along_the_normal():
    model = KelvinVoigt(TABLE, stiffness=1e4, damping=50.0)
    contact = model.contact_force(at_depth(2e-3), down(0.1))
    # F_n = k δ + c δ̇ = 20 + 5 N, on the environment along −n̂ (pressing down).
    np.testing.assert_allclose(contact.force_on_environment, [0.0, 0.0, -25.0], atol=1e-12)
    assert contact.penetration == pytest.approx(2e-3)
    assert contact.in_contact


def test_hunt_crossley_is_nonlinear_and_continuous_at_impact():
    model = HuntCrossley(TABLE, stiffness=1e6, damping=3e5, exponent=1.5)
    delta, rate = 1e-3, 0.2
    contact = model.contact_force(at_depth(delta), down(rate))
    expected = delta**1.5 * (1e6 + 3e5 * rate)
    np.testing.assert_allclose(contact.force_on_environment, [0.0, 0.0, -expected], rtol=1e-12)
    # Zero force at zero penetration whatever the impact speed (Kelvin-Voigt jumps by c δ̇).
    grazing = model.contact_force(at_depth(1e-12), down(1.0))
    assert np.linalg.norm(grazing.force_on_environment) < 1e-9
    kelvin_voigt = KelvinVoigt(TABLE, stiffness=1e4, damping=50.0)
    jump = kelvin_voigt.contact_force(at_depth(1e-12), down(1.0)).force_on_environment
    assert np.linalg.norm(jump) == pytest.approx(50.0, rel=1e-6)


def test_hunt_crossley_local_stiffness_is_the_slope_of_the_static_law():
    model = HuntCrossley(TABLE, stiffness=1e6, damping=0.0, exponent=1.5)
    force = 10.0
    delta = (force / 1e6) ** (1 / 1.5)
    step = 1e-9
    slope = (model.normal_force(delta + step, 0.0) - model.normal_force(delta - step, 0.0)) / (
        2 * step
    )
    assert model.local_stiffness(force) == pytest.approx(slope, rel=1e-6)


@pytest.mark.parametrize(
    "model",
    [
        LinearSpring(TABLE, stiffness=1e4),
        KelvinVoigt(TABLE, stiffness=1e4, damping=50.0),
        HuntCrossley(TABLE, stiffness=1e6, damping=3e5),
    ],
    ids=["linear_spring", "kelvin_voigt", "hunt_crossley"],
)
def test_no_adhesion_in_free_space_or_when_withdrawing_fast(model):
    free = model.contact_force(at_depth(-1e-3), down(0.5))
    np.testing.assert_array_equal(free.force_on_environment, np.zeros(3))
    assert not free.in_contact
    # Withdrawing at 10 m/s from 1 mm: a damper would pull (k δ + c δ̇ < 0); it is clipped.
    withdrawing = model.contact_force(at_depth(1e-3), down(-10.0))
    normal_push = -withdrawing.force_on_environment @ TABLE.normal
    assert normal_push >= 0.0
    if not isinstance(model, LinearSpring):
        assert normal_push == 0.0 and not withdrawing.in_contact


def loop_work(model, depth: float, frequency: float, tangential_speed: float = 0.0) -> float:
    """Work [J] done on the environment over one sinusoidal press cycle (trapezoid rule)."""
    t = np.linspace(0.0, 1.0 / frequency, 20001)
    omega = 2 * np.pi * frequency
    delta = 0.5 * depth * (1 - np.cos(omega * t))
    rate = 0.5 * depth * omega * np.sin(omega * t)
    power = np.empty_like(t)
    for i, (d, r) in enumerate(zip(delta, rate, strict=True)):
        velocity = down(r) + np.array([tangential_speed, 0.0, 0.0])
        force = model.contact_force(at_depth(d), velocity).force_on_environment
        power[i] = force @ velocity
    return float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(t)))


def test_damped_models_dissipate_over_a_press_cycle_and_the_spring_does_not():
    spring = LinearSpring(TABLE, stiffness=1e4)
    assert loop_work(spring, 2e-3, 5.0) == pytest.approx(0.0, abs=1e-9)
    damper = KelvinVoigt(TABLE, stiffness=1e4, damping=50.0)
    # Work of an unclipped damper c δ̇² over a cycle: c A² ω π. Near δ = 0 on the way out
    # k δ + c δ̇ < 0 is clipped (no pull), so a little less is dissipated.
    amplitude, omega = 1e-3, 2 * np.pi * 5.0
    unclipped = 50.0 * amplitude**2 * omega * np.pi
    assert 0.99 * unclipped < loop_work(damper, 2e-3, 5.0) < unclipped
    assert loop_work(HuntCrossley(TABLE, stiffness=1e6, damping=3e5), 2e-3, 5.0) > 1e-5


# ------------------------------------------------------------------------------ friction
FRICTION = FrictionParams(coulomb=0.3, viscous=2.0, regularization_velocity=1e-3)


def test_friction_opposes_sliding_with_coulomb_plus_viscous_magnitude():
    model = FrictionalContact(KelvinVoigt(TABLE, stiffness=1e4, damping=0.0), FRICTION)
    velocity = np.array([0.05, 0.0, 0.0])
    contact = model.contact_force(at_depth(1e-3), velocity)
    normal_force = 10.0
    tangential = contact.force_on_environment[:2]
    # The tool drags the table along +x; the robot feels the opposite.
    expected = 0.3 * normal_force * np.tanh(0.05 / 1e-3) + 2.0 * 0.05
    np.testing.assert_allclose(tangential, [expected, 0.0], rtol=1e-12)
    assert contact.force_on_environment[2] == pytest.approx(-normal_force)
    # Friction power on the robot, −F̄·v, is never positive.
    rng = np.random.default_rng(0)
    for velocity in rng.normal(0.0, 0.02, (50, 3)):
        force = model.contact_force(at_depth(1e-3), velocity).force_on_environment
        tangential_velocity = velocity - (velocity @ TABLE.normal) * TABLE.normal
        tangential_force = force - (force @ TABLE.normal) * TABLE.normal
        assert tangential_force @ tangential_velocity >= 0.0


def test_friction_is_smooth_through_zero_slip_and_absent_without_normal_force():
    model = FrictionalContact(KelvinVoigt(TABLE, stiffness=1e4, damping=0.0), FRICTION)
    at_rest = model.contact_force(at_depth(1e-3), np.zeros(3)).force_on_environment
    np.testing.assert_allclose(at_rest[:2], [0.0, 0.0], atol=1e-15)
    creeping = model.contact_force(at_depth(1e-3), np.array([1e-9, 0.0, 0.0]))
    # Below v_s the Coulomb part is a damper of slope μ F_n / v_s.
    assert creeping.force_on_environment[0] == pytest.approx(
        (0.3 * 10.0 / 1e-3 + 2.0) * 1e-9, rel=1e-6
    )
    airborne = model.contact_force(at_depth(-1e-3), np.array([0.1, 0.0, 0.0]))
    np.testing.assert_array_equal(airborne.force_on_environment, np.zeros(3))


def test_friction_dissipates_over_a_press_cycle_while_sliding():
    base = KelvinVoigt(TABLE, stiffness=1e4, damping=0.0)
    sliding = FrictionalContact(base, FRICTION)
    assert loop_work(base, 2e-3, 5.0, tangential_speed=0.05) == pytest.approx(0.0, abs=1e-9)
    assert loop_work(sliding, 2e-3, 5.0, tangential_speed=0.05) > 1e-3


def test_friction_acts_in_the_local_tangent_plane_of_a_curved_surface():
    ball = Sphere(np.zeros(3), 0.3)
    model = FrictionalContact(KelvinVoigt(ball, stiffness=1e4, damping=0.0), FRICTION)
    point = 0.299 * np.array([0.6, 0.0, 0.8])
    velocity = np.array([0.0, 0.1, 0.0])
    force = model.contact_force(point, velocity).force_on_environment
    normal = ball.normal_at(point)
    assert -force @ normal == pytest.approx(10.0, rel=1e-9)
    tangential = force - (force @ normal) * normal
    np.testing.assert_allclose(tangential / np.linalg.norm(tangential), [0.0, 1.0, 0.0], atol=1e-12)


# ------------------------------------------------------------------------------ from a config
def test_contact_models_build_from_config_sections_with_friction():
    model = build_contact_model(
        {"type": "hunt_crossley", "stiffness": 1e6, "damping": 1e3, "friction": {"coulomb": 0.5}},
        "environment.contact",
        TABLE,
    )
    assert isinstance(model, FrictionalContact)
    assert isinstance(model.contact, HuntCrossley)
    assert model.friction.coulomb == 0.5
    assert model.registered_name == "hunt_crossley"
    plain = build_contact_model(
        {"type": "kelvin_voigt", "stiffness": 1e4, "damping": 5.0}, "environment.contact", TABLE
    )
    assert plain.stiffness == 1e4  # the linear k the controller's k̂ defaults to


@pytest.mark.parametrize(
    ("section", "message"),
    [
        (
            {"type": "kelvin_voigt", "stiffness": 1e4},
            "environment.contact.damping: Field required",
        ),
        (
            {"type": "hunt_crossley", "stiffness": 1e6, "damping": 1.0, "exponent": 0.5},
            "environment.contact.exponent",
        ),
        (
            {"type": "kelvin_voigt", "stiffness": 1e4, "damping": 1.0, "friction": {"mu": 0.3}},
            "environment.contact.friction.mu: unknown key",
        ),
        (
            {"type": "kelvin_voigt", "stiffness": 1e4, "damping": 1.0, "friction": {"coulomb": -1}},
            "environment.contact.friction.coulomb",
        ),
        ("kelvin_voigt", "environment.contact: expected a mapping"),
    ],
)
def test_bad_contact_sections_name_the_key(section, message):
    with pytest.raises(ConfigError, match=message):
        build_contact_model(section, "environment.contact", TABLE)
