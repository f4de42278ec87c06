"""Eq. (3) on a plane, unilateral and bilateral; registry by name and by import path."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.contacts import CONTACT_MODELS, ContactForce, ContactModel, LinearSpring, Plane
from afsmc_pin.exceptions import UnknownPluginError
from afsmc_pin.registry import build_plugin

WALL = Plane(np.array([0.61, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0]))


def test_force_is_k_times_penetration_into_the_wall():
    spring = LinearSpring(WALL, stiffness=1e4)
    contact = spring.contact_force(np.array([0.6121, 0.3, 0.0]), np.zeros(3))
    np.testing.assert_allclose(contact.force_on_environment, [21.0, 0.0, 0.0], atol=1e-9)
    assert contact.penetration == pytest.approx(0.0021)
    assert contact.in_contact


def test_unilateral_spring_never_pulls():
    spring = LinearSpring(WALL, stiffness=1e4)
    contact = spring.contact_force(np.array([0.60, 0.0, 0.0]), np.zeros(3))
    np.testing.assert_array_equal(contact.force_on_environment, np.zeros(3))
    assert not contact.in_contact


def test_bilateral_spring_pulls_off_the_surface():
    spring = LinearSpring(WALL, stiffness=1e4, unilateral=False)
    contact = spring.contact_force(np.array([0.60, 0.0, 0.0]), np.zeros(3))
    np.testing.assert_allclose(contact.force_on_environment, [-100.0, 0.0, 0.0], atol=1e-9)


def test_unknown_contact_model_lists_the_registered_ones():
    with pytest.raises(UnknownPluginError, match="unknown contact model 'spring'.*linear_spring"):
        build_plugin(CONTACT_MODELS, {"type": "spring"}, "environment.contact", surface=WALL)


class ConstantPush(ContactModel):
    """A user's own model, named in YAML as 'test_linear_spring:ConstantPush'."""

    from afsmc_pin.validation import StrictModel as _Strict

    class Params(_Strict):
        force: float

    def __init__(self, surface, force):
        super().__init__(surface)
        self.force = force

    @classmethod
    def from_params(cls, params, **context):
        return cls(context["surface"], params.force)

    def contact_force(self, position_world, velocity_world):
        return ContactForce(np.array([self.force, 0.0, 0.0]), 0.0, True)


def test_user_model_by_import_path_gets_the_same_validation():
    model = build_plugin(
        CONTACT_MODELS,
        {"type": "test_linear_spring:ConstantPush", "force": 3.0},
        "environment.contact",
        surface=WALL,
    )
    assert model.contact_force(np.zeros(3), np.zeros(3)).force_on_environment[0] == 3.0
    with pytest.raises(UnknownPluginError):
        build_plugin(CONTACT_MODELS, {"type": "numpy:ndarray"}, "environment.contact")
    from afsmc_pin.exceptions import ConfigError

    with pytest.raises(ConfigError, match="environment.contact.forse: unknown key"):
        build_plugin(
            CONTACT_MODELS,
            {"type": "test_linear_spring:ConstantPush", "forse": 3.0},
            "environment.contact",
            surface=WALL,
        )
